#include <gtest/gtest.h>

#include <cstring>

#include "think2sing/core/error.h"
#include "think2sing/io/npy.h"
#include "think2sing/io/npz.h"
#include "think2sing/io/zip.h"
#include "test-support.h"

namespace t2s {
namespace {

std::string npy_with_header(const std::string& header, const std::string& payload) {
  std::string h = header;
  std::size_t total = 10 + h.size() + 1;
  h.append((64 - total % 64) % 64, ' ');
  h += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(h.size() & 0xff);
  out += static_cast<char>(h.size() >> 8);
  return out + h + payload;
}

TEST(Npy, Float32RoundTrip) {
  auto a = npy_float32({2, 3}, {1, 2, 3, 4, 5, 6});
  auto bytes = serialize_npy(a);
  EXPECT_EQ(bytes.size() % 64, 24u % 64);  // header padded to 64, then 24 payload bytes
  auto b = parse_npy(bytes, "x");
  EXPECT_EQ(b.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(b.to_float("x"), (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(b.descr(), "<f4");
}

TEST(Npy, UnicodeScalarAndArray) {
  auto s = parse_npy(serialize_npy(npy_unicode({"t2s-head-v1"}, true)), "x");
  EXPECT_TRUE(s.shape.empty());
  EXPECT_EQ(s.to_strings("x"), (std::vector<std::string>{"t2s-head-v1"}));
  auto v = parse_npy(serialize_npy(npy_unicode({"a", "jawOpen", "é"}, false)), "x");
  EXPECT_EQ(v.to_strings("x"), (std::vector<std::string>{"a", "jawOpen", "é"}));
}

TEST(Npy, BigEndianFloat64AndFortranOrder) {
  // 2x2 matrix [[1, 2], [3, 4]] stored big-endian, Fortran order: 1, 3, 2, 4
  std::string payload;
  for (double v : {1.0, 3.0, 2.0, 4.0}) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    for (int k = 7; k >= 0; --k) payload += static_cast<char>(b[k]);
  }
  auto a = parse_npy(npy_with_header("{'descr': '>f8', 'fortran_order': True, 'shape': (2, 2), }", payload), "x");
  EXPECT_EQ(a.to_double("x"), (std::vector<double>{1, 2, 3, 4}));
}

TEST(Npy, RefusesObjectArraysTruncationAndGarbage) {
  EXPECT_THROW(parse_npy(npy_with_header("{'descr': '|O', 'fortran_order': False, 'shape': (1,), }", "12345678"), "x"), UserError);
  EXPECT_THROW(parse_npy(npy_with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (100,), }", "1234"), "x"), UserError);
  EXPECT_THROW(parse_npy("hello world, not numpy", "x"), UserError);
  EXPECT_THROW(parse_npy(npy_with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999,), }", ""), "x"), UserError);
  try {
    parse_npy(npy_with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (100,), }", "1234"), "motion.npz:expression");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("motion.npz:expression"), std::string::npos) << e.what();
  }
}

TEST(Npz, StoredAndDeflatedRoundTrip) {
  auto dir = test::scratch_dir("npz-roundtrip");
  std::map<std::string, NpyArray> arrays;
  std::vector<float> big(10000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<float>(i % 7);
  arrays["a"] = npy_float32({100, 100}, big);
  arrays["name"] = npy_unicode({"x"}, true);
  for (bool compress : {false, true}) {
    auto path = dir / (compress ? "c.npz" : "s.npz");
    write_npz(path, arrays, compress);
    auto back = read_npz(path);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back["a"].to_float("a"), big);
    EXPECT_EQ(back["name"].to_strings("n")[0], "x");
  }
  EXPECT_LT(std::filesystem::file_size(dir / "c.npz"), std::filesystem::file_size(dir / "s.npz"));
}

TEST(Npz, RefusesTruncatedEmptyAndLyingArchives) {
  auto dir = test::scratch_dir("npz-hostile");
  std::map<std::string, NpyArray> arrays{{"a", npy_float32({4}, {1, 2, 3, 4})}};
  write_npz(dir / "good.npz", arrays);
  std::string good = test::read_file(dir / "good.npz");
  test::write_file(dir / "empty.npz", "");
  test::write_file(dir / "trunc.npz", good.substr(0, good.size() / 2));
  std::string flipped = good;
  flipped[60] ^= 0x5a;  // inside the first member's data: CRC mismatch
  test::write_file(dir / "crc.npz", flipped);
  for (const char* name : {"empty.npz", "trunc.npz", "crc.npz"}) {
    EXPECT_THROW(read_npz(dir / name), InputError) << name;
  }
  EXPECT_THROW(read_npz(dir / "missing.npz"), InputError);
}

TEST(Zip, DeflateBombIsRefusedBeforeInflating) {
  // A member that inflates to 64 MiB but declares 1 KiB: the reader stops at the declared size.
  ZipWriter w;
  std::string zeros(64u << 20, '\0');
  w.add("bomb.npy", zeros, true);
  std::string archive = w.finish();
  // Patch the central directory's uncompressed size (offset 24 in the entry) down to 1024.
  auto cd = archive.rfind(std::string("PK\x01\x02", 4));
  ASSERT_NE(cd, std::string::npos);
  archive[cd + 24] = 0;
  archive[cd + 25] = 4;
  archive[cd + 26] = 0;
  archive[cd + 27] = 0;
  ZipReader r(archive, "bomb.npz");
  EXPECT_THROW(r.read(r.members()[0]), InputError);
  // And a member that honestly declares more than the caller's limit is refused outright.
  ZipReader honest(w.finish(), "big.npz");
  EXPECT_THROW(honest.read(honest.members()[0], 1u << 20), InputError);
}

}  // namespace
}  // namespace t2s
