#include "think2sing/core/data-path.h"

#include <unistd.h>

#include <cstdlib>

namespace t2s {
namespace fs = std::filesystem;

std::vector<fs::path> data_search_path(const char* env, const std::string& installed, const std::string& source) {
  std::vector<fs::path> dirs;
  if (const char* value = std::getenv(env); value && *value) dirs.emplace_back(value);
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    dirs.push_back(fs::path(std::string(exe, static_cast<std::size_t>(n))).parent_path().parent_path() / "share" /
                   "think2sing" / installed);
  }
  dirs.push_back(fs::path(THINK2SING_SOURCE_DIR) / source);
  return dirs;
}

std::optional<fs::path> find_data_file(const char* env, const std::string& installed, const std::string& source,
                                       const std::string& name) {
  for (const fs::path& dir : data_search_path(env, installed, source)) {
    std::error_code ec;
    if (fs::is_regular_file(dir / name, ec)) return dir / name;
  }
  return std::nullopt;
}

}  // namespace t2s
