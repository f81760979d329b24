// libFuzzer target: the user's avatar (export/avatar.h: our GLB container and byte-range checks,
// tinygltf's parse, the morph-target and bone mapping) through a scratch file, as --avatar reads
// it. An InputError is the expected answer; anything else is a finding. An avatar that reads is
// driven by a short motion and the output must read back.
#include "fuzz-support.h"
#include "think2sing/core/error.h"
#include "think2sing/export/avatar.h"
#include "think2sing/head/builtin-head.h"

using namespace t2s;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::as_file(data, size, ".glb");
  AvatarReport report;
  try {
    report = inspect_avatar(path);
  } catch (const UserError&) {
    return 0;
  }
  const auto head = make_builtin_head();
  MotionSequence m = MotionSequence::zeros(4, head->num_expressions(), 30.0f, head->id());
  m.expression_names = head->expression_names();
  m.jaw_pose[3] = 0.2f;
  m.neck_pose[7] = 0.3f;
  const auto out = path.string() + ".out.glb";
  write_driven_avatar(path, out, m, *head);  // must not throw: it read
  const AvatarReport again = inspect_avatar(out);
  if (again.found != report.found || again.head_node != report.head_node) __builtin_trap();
  return 0;
}
