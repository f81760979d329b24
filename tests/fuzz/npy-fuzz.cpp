// libFuzzer target: one .npy array (io/npy.h): header dict, dtypes, byte order, Fortran order,
// shapes. A UserError is the expected answer; anything else is a finding. A parsed array
// serialises and parses back to the same shape and bytes.
#include "fuzz-support.h"
#include "think2sing/core/error.h"
#include "think2sing/io/npy.h"

using namespace t2s;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  NpyArray a;
  try {
    a = parse_npy(fuzz::as_text(data, size), "fuzz.npy");
  } catch (const UserError&) {
    return 0;
  }
  if (a.data.size() != a.size() * a.itemsize) __builtin_trap();
  try {
    (void)a.to_double("fuzz.npy");
  } catch (const UserError&) {
  }
  try {
    (void)a.to_strings("fuzz.npy");
  } catch (const UserError&) {
  }
  const NpyArray b = parse_npy(serialize_npy(a), "written.npy");  // must not throw
  if (b.shape != a.shape || b.data != a.data || b.kind != a.kind || b.itemsize != a.itemsize) __builtin_trap();
  return 0;
}
