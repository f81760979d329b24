#include "think2sing/io/npy.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

[[noreturn]] void fail(const std::string& context, const std::string& what) {
  throw UserError(context + ": " + what);
}

// A tiny parser for the Python dict literal in an .npy header:
//   {'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }
struct HeaderParser {
  std::string_view s;
  std::size_t p = 0;
  std::string context;

  void ws() {
    while (p < s.size() && (s[p] == ' ' || s[p] == '\t' || s[p] == '\n')) ++p;
  }
  bool eat(char c) {
    ws();
    if (p < s.size() && s[p] == c) {
      ++p;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(context, std::string("malformed .npy header: expected '") + c + "'");
  }
  std::string str() {
    ws();
    if (p >= s.size() || (s[p] != '\'' && s[p] != '"')) fail(context, "malformed .npy header: expected a string");
    char q = s[p++];
    auto e = s.find(q, p);
    if (e == std::string_view::npos) fail(context, "malformed .npy header: unterminated string");
    std::string out(s.substr(p, e - p));
    p = e + 1;
    return out;
  }
  bool boolean() {
    ws();
    if (s.substr(p, 4) == "True") {
      p += 4;
      return true;
    }
    if (s.substr(p, 5) == "False") {
      p += 5;
      return false;
    }
    fail(context, "malformed .npy header: expected True/False");
  }
  std::vector<std::size_t> tuple() {
    expect('(');
    std::vector<std::size_t> dims;
    while (!eat(')')) {
      ws();
      std::size_t v = 0;
      std::size_t start = p;
      while (p < s.size() && s[p] >= '0' && s[p] <= '9') {
        if (v > (std::size_t{1} << 40)) fail(context, "array dimension too large");
        v = v * 10 + static_cast<std::size_t>(s[p] - '0');
        ++p;
      }
      if (p == start) fail(context, "malformed .npy header: bad shape");
      dims.push_back(v);
      if (!eat(',')) {
        expect(')');
        break;
      }
    }
    return dims;
  }
};

bool host_little_endian() {
  std::uint16_t x = 1;
  unsigned char c;
  std::memcpy(&c, &x, 1);
  return c == 1;
}

template <typename T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

std::size_t NpyArray::size() const {
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}

std::string NpyArray::descr() const {
  switch (kind) {
    case NpyKind::kFloat: return "<f" + std::to_string(itemsize);
    case NpyKind::kInt: return itemsize == 1 ? "|i1" : "<i" + std::to_string(itemsize);
    case NpyKind::kUInt: return itemsize == 1 ? "|u1" : "<u" + std::to_string(itemsize);
    case NpyKind::kBool: return "|b1";
    case NpyKind::kUnicode: return "<U" + std::to_string(itemsize / 4);
    case NpyKind::kBytes: return "|S" + std::to_string(itemsize);
  }
  return "";
}

std::vector<double> NpyArray::to_double(const std::string& context) const {
  const std::size_t n = size();
  std::vector<double> out(n);
  const char* p = data.data();
  for (std::size_t i = 0; i < n; ++i, p += itemsize) {
    switch (kind) {
      case NpyKind::kFloat:
        if (itemsize == 4) out[i] = load<float>(p);
        else if (itemsize == 8) out[i] = load<double>(p);
        else fail(context, "unsupported float width " + std::to_string(itemsize));
        break;
      case NpyKind::kInt:
        if (itemsize == 1) out[i] = load<std::int8_t>(p);
        else if (itemsize == 2) out[i] = load<std::int16_t>(p);
        else if (itemsize == 4) out[i] = load<std::int32_t>(p);
        else out[i] = static_cast<double>(load<std::int64_t>(p));
        break;
      case NpyKind::kUInt:
      case NpyKind::kBool:
        if (itemsize == 1) out[i] = load<std::uint8_t>(p);
        else if (itemsize == 2) out[i] = load<std::uint16_t>(p);
        else if (itemsize == 4) out[i] = load<std::uint32_t>(p);
        else out[i] = static_cast<double>(load<std::uint64_t>(p));
        break;
      default:
        fail(context, "expected a numeric array, found dtype " + descr());
    }
  }
  return out;
}

std::vector<float> NpyArray::to_float(const std::string& context) const {
  auto d = to_double(context);
  return std::vector<float>(d.begin(), d.end());
}

std::vector<std::string> NpyArray::to_strings(const std::string& context) const {
  if (kind != NpyKind::kUnicode && kind != NpyKind::kBytes) {
    fail(context, "expected a string array, found dtype " + descr());
  }
  std::vector<std::string> out;
  const std::size_t n = size();
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = data.data() + i * itemsize;
    std::string s;
    if (kind == NpyKind::kBytes) {
      s.assign(p, strnlen(p, itemsize));
    } else {
      for (std::size_t c = 0; c < itemsize / 4; ++c) {
        auto cp = load<std::uint32_t>(p + 4 * c);
        if (cp == 0) break;
        if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) fail(context, "invalid unicode code point in string");
        if (cp < 0x80) {
          s += static_cast<char>(cp);
        } else if (cp < 0x800) {
          s += static_cast<char>(0xC0 | (cp >> 6));
          s += static_cast<char>(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
          s += static_cast<char>(0xE0 | (cp >> 12));
          s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
          s += static_cast<char>(0x80 | (cp & 0x3F));
        } else {
          s += static_cast<char>(0xF0 | (cp >> 18));
          s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
          s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
          s += static_cast<char>(0x80 | (cp & 0x3F));
        }
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

NpyArray parse_npy(std::string_view bytes, const std::string& context) {
  if (bytes.size() < 10 || bytes.substr(0, 6) != std::string_view("\x93NUMPY", 6)) {
    fail(context, "not a .npy array (bad magic)");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len, header_start;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) fail(context, "truncated .npy header");
    header_len = 0;
    for (int k = 3; k >= 0; --k) header_len = (header_len << 8) | static_cast<unsigned char>(bytes[8 + k]);
    header_start = 12;
  } else {
    fail(context, "unsupported .npy format version " + std::to_string(major));
  }
  if (header_start + header_len > bytes.size()) fail(context, "truncated .npy header");
  HeaderParser hp{bytes.substr(header_start, header_len), 0, context};
  std::string descr;
  bool fortran = false;
  bool have_shape = false;
  NpyArray a;
  hp.expect('{');
  while (!hp.eat('}')) {
    std::string key = hp.str();
    hp.expect(':');
    if (key == "descr") {
      hp.ws();
      if (hp.p < hp.s.size() && hp.s[hp.p] == '[') fail(context, "structured dtypes are not supported");
      descr = hp.str();
    } else if (key == "fortran_order") {
      fortran = hp.boolean();
    } else if (key == "shape") {
      a.shape = hp.tuple();
      have_shape = true;
    } else {
      fail(context, "unexpected key '" + key + "' in .npy header");
    }
    if (!hp.eat(',')) {
      hp.expect('}');
      break;
    }
  }
  if (descr.size() < 3 || !have_shape) fail(context, "incomplete .npy header");
  char order = descr[0];
  char code = descr[1];
  std::size_t width = 0;
  for (std::size_t i = 2; i < descr.size(); ++i) {
    if (descr[i] < '0' || descr[i] > '9' || width > 100000) fail(context, "unsupported dtype '" + descr + "'");
    width = width * 10 + static_cast<std::size_t>(descr[i] - '0');
  }
  switch (code) {
    case 'f': a.kind = NpyKind::kFloat; a.itemsize = width; break;
    case 'i': a.kind = NpyKind::kInt; a.itemsize = width; break;
    case 'u': a.kind = NpyKind::kUInt; a.itemsize = width; break;
    case 'b': a.kind = NpyKind::kBool; a.itemsize = width; break;
    case 'U': a.kind = NpyKind::kUnicode; a.itemsize = width * 4; break;
    case 'S': a.kind = NpyKind::kBytes; a.itemsize = width; break;
    case 'O': fail(context, "object (pickled) arrays are not supported; save plain numeric or string arrays");
    default: fail(context, "unsupported dtype '" + descr + "'");
  }
  bool numeric = a.kind == NpyKind::kFloat || a.kind == NpyKind::kInt || a.kind == NpyKind::kUInt || a.kind == NpyKind::kBool;
  if (numeric && !(a.itemsize == 1 || a.itemsize == 2 || a.itemsize == 4 || a.itemsize == 8)) {
    fail(context, "unsupported dtype '" + descr + "'");
  }
  if (a.kind == NpyKind::kFloat && a.itemsize < 4) fail(context, "float16 arrays are not supported");
  // numpy's bool is one byte; '<b8' is no numpy dtype (and would be written back as '|b1').
  if (a.kind == NpyKind::kBool && a.itemsize != 1) fail(context, "unsupported dtype '" + descr + "'");
  if (a.itemsize == 0) fail(context, "zero-width dtype '" + descr + "'");
  // Element count with overflow guard, then size check against the payload.
  std::size_t count = 1;
  for (auto d : a.shape) {
    if (d != 0 && count > (std::size_t{1} << 40) / d) fail(context, "array is implausibly large");
    count *= d;
  }
  const std::size_t payload = bytes.size() - header_start - header_len;
  if (count > payload / a.itemsize) {
    fail(context, "array data is truncated: shape needs " + std::to_string(count * a.itemsize) + " bytes, file has " +
                      std::to_string(payload));
  }
  a.data.assign(bytes.substr(header_start + header_len, count * a.itemsize));
  // Byte order: '>' big-endian, '<' little, '|' not applicable, '=' native.
  bool swap = (order == '>' && host_little_endian()) || (order == '<' && !host_little_endian());
  if (order != '<' && order != '>' && order != '|' && order != '=') fail(context, "bad byte order in dtype '" + descr + "'");
  std::size_t unit = a.kind == NpyKind::kUnicode ? 4 : (a.kind == NpyKind::kBytes ? 1 : a.itemsize);
  if (swap && unit > 1) {
    for (std::size_t i = 0; i + unit <= a.data.size(); i += unit) std::reverse(a.data.begin() + i, a.data.begin() + i + unit);
  }
  // Fortran order: transpose into C order.
  if (fortran && a.shape.size() > 1 && count > 0) {
    const std::size_t nd = a.shape.size();
    std::string c_data(a.data.size(), '\0');
    std::vector<std::size_t> f_stride(nd), idx(nd, 0);
    f_stride[0] = 1;
    for (std::size_t k = 1; k < nd; ++k) f_stride[k] = f_stride[k - 1] * a.shape[k - 1];
    for (std::size_t c = 0; c < count; ++c) {
      std::size_t f = 0;
      for (std::size_t k = 0; k < nd; ++k) f += idx[k] * f_stride[k];
      std::memcpy(&c_data[c * a.itemsize], &a.data[f * a.itemsize], a.itemsize);
      for (std::size_t k = nd; k-- > 0;) {
        if (++idx[k] < a.shape[k]) break;
        idx[k] = 0;
      }
    }
    a.data.swap(c_data);
  }
  return a;
}

std::string serialize_npy(const NpyArray& a) {
  std::string shape = "(";
  for (std::size_t i = 0; i < a.shape.size(); ++i) {
    shape += std::to_string(a.shape[i]);
    if (a.shape.size() == 1 || i + 1 < a.shape.size()) shape += ",";
    if (i + 1 < a.shape.size()) shape += " ";
  }
  shape += ")";
  std::string header = "{'descr': '" + a.descr() + "', 'fortran_order': False, 'shape': " + shape + ", }";
  // Pad with spaces so that magic + length + header + '\n' is a multiple of 64 bytes.
  std::size_t prefix = 10;
  std::size_t total = prefix + header.size() + 1;
  bool v2 = false;
  if (total + (64 - total % 64) % 64 > 65535 + 10) {
    v2 = true;
    prefix = 12;
    total = prefix + header.size() + 1;
  }
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY", 6);
  out += static_cast<char>(v2 ? 2 : 1);
  out += '\0';
  std::size_t hl = header.size();
  out += static_cast<char>(hl & 0xff);
  out += static_cast<char>((hl >> 8) & 0xff);
  if (v2) {
    out += static_cast<char>((hl >> 16) & 0xff);
    out += static_cast<char>((hl >> 24) & 0xff);
  }
  out += header;
  out += a.data;
  return out;
}

NpyArray npy_float32(std::vector<std::size_t> shape, const std::vector<float>& values) {
  NpyArray a;
  a.kind = NpyKind::kFloat;
  a.itemsize = 4;
  a.shape = std::move(shape);
  if (a.size() != values.size()) throw InternalError("npy_float32: shape does not match value count");
  a.data.resize(values.size() * 4);
  if (!values.empty()) std::memcpy(a.data.data(), values.data(), a.data.size());
  return a;
}

NpyArray npy_float32_scalar(float value) { return npy_float32({}, {value}); }

NpyArray npy_unicode(const std::vector<std::string>& values, bool scalar) {
  // Decode UTF-8 to code points; width = longest string (at least 1, as numpy does).
  std::vector<std::vector<std::uint32_t>> cps;
  std::size_t width = 1;
  for (const auto& s : values) {
    std::vector<std::uint32_t> v;
    for (std::size_t i = 0; i < s.size();) {
      auto c = static_cast<unsigned char>(s[i]);
      std::uint32_t cp;
      std::size_t len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : 4;
      cp = len == 1 ? c : len == 2 ? (c & 0x1F) : len == 3 ? (c & 0x0F) : (c & 0x07);
      for (std::size_t k = 1; k < len && i + k < s.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
      v.push_back(cp);
      i += len;
    }
    width = std::max(width, v.size());
    cps.push_back(std::move(v));
  }
  NpyArray a;
  a.kind = NpyKind::kUnicode;
  a.itemsize = width * 4;
  if (!scalar) a.shape = {values.size()};
  a.data.assign(values.size() * a.itemsize, '\0');
  for (std::size_t i = 0; i < cps.size(); ++i) {
    for (std::size_t k = 0; k < cps[i].size(); ++k) std::memcpy(&a.data[i * a.itemsize + 4 * k], &cps[i][k], 4);
  }
  if (scalar && values.size() != 1) throw InternalError("npy_unicode: scalar needs exactly one string");
  return a;
}

}  // namespace t2s
