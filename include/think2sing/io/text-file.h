#pragma once
// Reading user-supplied text files (lyrics, subtitles): size-limited, BOM stripped,
// UTF-8 validated, split into lines with LF, CRLF or CR endings.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace t2s {

inline constexpr std::size_t kMaxTextFileBytes = 64u << 20;  // 64 MiB

// Byte offset of the first invalid UTF-8 sequence, or nullopt when `text` is valid UTF-8.
std::optional<std::size_t> find_invalid_utf8(std::string_view text);

// The code points of UTF-8 text; each byte that does not start a valid sequence (a bad lead, a
// missing continuation, an overlong form, a surrogate, past U+10FFFF) is one U+FFFD.
std::u32string decode_utf8(std::string_view utf8);

// UTF-8 of code points (each below U+110000).
std::string encode_utf8(std::u32string_view code_points);

// At most `max_bytes` of `bytes` as valid UTF-8, for messages quoting foreign text (an HTTP body, a
// model's answer): cut at a code point boundary, each invalid byte replaced by '?'.
std::string utf8_excerpt(std::string_view bytes, std::size_t max_bytes);

// Reads a text file whole. Throws InputError when missing, unreadable, larger than
// `max_bytes`, or not UTF-8 (the message names the line and column of the bad byte).
// A UTF-8 byte-order mark is removed.
std::string read_text_file(const std::filesystem::path& path, std::size_t max_bytes = kMaxTextFileBytes);

// Validates `text` (already in memory, from `source`) like read_text_file does; returns it without BOM.
std::string checked_utf8_text(std::string text, const std::string& source);

// Splits into lines; "\r\n", "\n" and "\r" all end a line; a missing final newline is fine.
std::vector<std::string_view> split_lines(std::string_view text);

// Strips ASCII whitespace at both ends.
std::string_view trim(std::string_view s);

// Trims and turns every run of spaces/tabs into one space.
std::string collapse_whitespace(std::string_view s);

// Reads a whole binary file; throws InputError when missing or larger than `max_bytes`.
std::string read_binary_file(const std::filesystem::path& path, std::size_t max_bytes);

}  // namespace t2s
