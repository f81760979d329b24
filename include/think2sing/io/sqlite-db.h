#pragma once
// A thin RAII wrapper over SQLite (the dataset index, the AGRA index, the LLM cache).
// Not thread-safe per object: use one Database per thread.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace t2s {

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& other) noexcept;

  // Binds are 1-based, as in SQLite.
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind_null(int index);
  Statement& bind(int index, const std::optional<double>& value);

  // Steps once; returns true while a row is available.
  bool step();
  // Runs to completion (for statements without results) and resets.
  void run();
  void reset();

  std::int64_t column_int(int index) const;
  double column_double(int index) const;
  std::optional<double> column_optional_double(int index) const;
  std::string column_text(int index) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

class Database {
 public:
  // Opens (creating when `create`) a database file. Throws UserError naming the file.
  Database(const std::filesystem::path& path, bool create);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(std::string_view sql);  // one or more statements without results
  Statement prepare(std::string_view sql);
  std::int64_t last_insert_id() const;
  const std::filesystem::path& path() const { return path_; }

  // BEGIN IMMEDIATE ... COMMIT; rolls back if `fn` throws.
  template <typename Fn>
  void transaction(Fn&& fn) {
    exec("BEGIN IMMEDIATE");
    try {
      fn();
    } catch (...) {
      exec("ROLLBACK");
      throw;
    }
    exec("COMMIT");
  }

 private:
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

}  // namespace t2s
