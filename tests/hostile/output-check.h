#pragma once
// Is an output file complete? Each kind is read back with the parser a user's next step would use
// (a killed or failed run must leave outputs that are either whole or absent).
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "test-support.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/io/npz.h"
#include "think2sing/io/srt.h"
#include "think2sing/model/checkpoint-file.h"
#include "think2sing/motion/motion-file.h"

namespace t2s::test {

// "" when `path` reads back whole, else what is wrong with it.
inline std::string incomplete_output(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  const std::string name = path.filename().string();
  try {
    if (ext == ".json") {
      const auto j = nlohmann::json::parse(read_file(path));
      (void)j;
    } else if (ext == ".jsonl") {
      // metrics.jsonl is appended line by line: every complete line parses; a killed run may
      // leave a last line without its newline (the trainer rewrites the log on --resume).
      const std::string text = read_file(path);
      std::size_t at = 0;
      for (std::size_t nl; (nl = text.find('\n', at)) != std::string::npos; at = nl + 1) {
        const auto j = nlohmann::json::parse(text.substr(at, nl - at));
        (void)j;
      }
    } else if (ext == ".srt") {
      (void)parse_srt(read_file(path), path.string());
    } else if (name == "motion.npz" || ext == ".npz") {
      (void)read_npz(path);
    } else if (ext == ".t2sf") {
      (void)read_frame_features(path);
    } else if (ext == ".t2s" || name.rfind("checkpoint", 0) == 0) {
      (void)read_checkpoint_file(path);
    } else if (ext == ".glb") {
      const std::string b = read_file(path);
      if (b.size() < 12 || b.compare(0, 4, "glTF") != 0) return "no glTF header";
      std::uint32_t length = 0;
      std::memcpy(&length, b.data() + 8, 4);
      if (length != b.size()) return "glTF length " + std::to_string(length) + " != file size " + std::to_string(b.size());
    } else if (ext == ".csv" || ext == ".md" || ext == ".txt" || ext == ".svg" || ext == ".html") {
      const std::string t = read_file(path);
      if (!t.empty() && t.back() != '\n' && ext != ".svg" && ext != ".html") return "does not end with a newline";
      if ((ext == ".svg" || ext == ".html") && t.find("</") == std::string::npos) return "no closing tag";
    } else if (ext == ".sqlite") {
      sqlite3* db = nullptr;
      std::string verdict = "cannot open";
      if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
        sqlite3_stmt* st = nullptr;
        if (sqlite3_prepare_v2(db, "PRAGMA quick_check", -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
          verdict = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
        sqlite3_finalize(st);
      }
      sqlite3_close(db);
      if (verdict != "ok") return "sqlite quick_check: " + verdict;
    } else if (ext == ".wav" || ext == ".mp4") {
      if (std::filesystem::file_size(path) == 0) return "empty";
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace t2s::test
