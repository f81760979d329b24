// libFuzzer target: .npz archives (io/zip.h, io/npz.h) and the motion file on top of them
// (motion/motion-file.h, through a scratch file since read_motion takes a path). A UserError is the
// expected answer; anything else is a finding. A motion that reads back writes and reads again.
#include "fuzz-support.h"
#include "think2sing/core/error.h"
#include "think2sing/io/npy.h"
#include "think2sing/io/zip.h"
#include "think2sing/motion/motion-file.h"

using namespace t2s;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    ZipReader zip(std::string(fuzz::as_text(data, size)), "fuzz.npz");
    for (const auto& m : zip.members()) {
      try {
        const NpyArray a = parse_npy(zip.read(m, 64u << 20), "fuzz.npz:" + m.name);
        (void)a.size();
      } catch (const UserError&) {
      }
    }
  } catch (const UserError&) {
  }
  const auto path = fuzz::as_file(data, size, ".npz");
  MotionSequence motion;
  try {
    motion = read_motion(path);
  } catch (const UserError&) {
    return 0;
  }
  const auto written = path.string() + ".out.npz";
  write_motion(written, motion);  // must not throw: it validated
  const MotionSequence again = read_motion(written);
  if (again.expression != motion.expression || again.jaw_pose != motion.jaw_pose || again.fps != motion.fps) __builtin_trap();
  return 0;
}
