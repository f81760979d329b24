#pragma once
// NumPy .npy arrays (format versions 1.0, 2.0, 3.0): numeric dtypes of any byte order,
// C or Fortran order, and fixed-width unicode ('<U') / byte ('|S') strings.
// Object (pickled) arrays are refused: they can execute code in numpy and mean nothing here.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace t2s {

enum class NpyKind { kFloat, kInt, kUInt, kBool, kUnicode, kBytes };

struct NpyArray {
  NpyKind kind = NpyKind::kFloat;
  std::size_t itemsize = 4;          // bytes per element (unicode: 4 per character)
  std::vector<std::size_t> shape;    // empty = 0-d scalar
  std::string data;                  // little-endian, C order, size() * itemsize bytes

  std::size_t size() const;          // number of elements
  std::string descr() const;         // numpy dtype string, e.g. "<f4", "<U12"

  // Numeric elements converted to double / float. Throws UserError for string arrays.
  std::vector<double> to_double(const std::string& context) const;
  std::vector<float> to_float(const std::string& context) const;
  // String elements (UTF-8), trailing NULs removed. Throws UserError for numeric arrays.
  std::vector<std::string> to_strings(const std::string& context) const;
};

// Parses a whole .npy file held in memory; `context` names it in errors (e.g. "motion.npz:expression").
NpyArray parse_npy(std::string_view bytes, const std::string& context);

// Serialises as format 1.0 (2.0 when the header needs it), the layout numpy itself writes.
std::string serialize_npy(const NpyArray& array);

NpyArray npy_float32(std::vector<std::size_t> shape, const std::vector<float>& values);
NpyArray npy_float32_scalar(float value);
NpyArray npy_unicode(const std::vector<std::string>& values, bool scalar);  // scalar: 0-d array of one string

}  // namespace t2s
