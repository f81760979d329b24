#include "think2sing/server/workspace.h"

#include <array>
#include <random>
#include <system_error>

#include <fmt/format.h>

#include "think2sing/core/error.h"

namespace t2s {
namespace fs = std::filesystem;

namespace {
constexpr std::size_t kSongIdLength = 16;

// Run outputs (animate-job.h) and the regenerate input.
constexpr std::array<std::string_view, 10> kRunFiles = {"analysis.json", "subtitles.srt", "motion.npz",
                                                        "head.glb",      "avatar.glb",    "livelink.csv",
                                                        "preview.mp4",   "run.json",      "edited.srt",
                                                        "job.json"};

bool is_under(const fs::path& root, const fs::path& p) {
  auto r = root.begin();
  auto q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (q == p.end() || *r != *q) return false;
  }
  return true;
}
}  // namespace

Workspace::Workspace(const fs::path& root) {
  std::error_code ec;
  fs::create_directories(root / "songs", ec);
  if (ec) throw UserError(fmt::format("cannot create the workspace '{}': {}", root.string(), ec.message()));
  root_ = fs::canonical(root, ec);
  if (ec) throw UserError(fmt::format("cannot open the workspace '{}': {}", root.string(), ec.message()));
}

std::string Workspace::create_song() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string id = fmt::format("{:016x}", rng());
    std::error_code ec;
    if (fs::create_directory(root_ / "songs" / id, ec)) return id;
    if (ec) throw UserError(fmt::format("cannot write to the workspace '{}': {}", root_.string(), ec.message()));
  }
  throw InternalError("no free song id after 100 attempts");
}

bool Workspace::is_song_id(std::string_view id) {
  if (id.size() != kSongIdLength) return false;
  for (char c : id) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

bool Workspace::is_run_file(std::string_view name) {
  for (auto f : kRunFiles) {
    if (f == name) return true;
  }
  return false;
}

std::optional<fs::path> Workspace::song_dir(std::string_view id) const {
  if (!is_song_id(id)) return std::nullopt;
  fs::path dir = root_ / "songs" / std::string(id);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

fs::path Workspace::run_dir(const fs::path& song, int run) const { return song / "runs" / std::to_string(run); }

std::optional<fs::path> Workspace::run_file(std::string_view id, int run, std::string_view name) const {
  if (run < 1 || !is_run_file(name)) return std::nullopt;
  auto song = song_dir(id);
  if (!song) return std::nullopt;
  return run_dir(*song, run) / std::string(name);
}

std::optional<fs::path> resolve_inside(const fs::path& root, std::string_view relative) {
  if (relative.empty() || relative.front() == '/') return std::nullopt;
  if (relative.find('\\') != std::string_view::npos || relative.find('\0') != std::string_view::npos) return std::nullopt;
  std::size_t pos = 0;
  while (pos <= relative.size()) {
    std::size_t slash = relative.find('/', pos);
    if (slash == std::string_view::npos) slash = relative.size();
    const std::string_view segment = relative.substr(pos, slash - pos);
    if (segment.empty() || segment == "." || segment == "..") return std::nullopt;
    pos = slash + 1;
  }
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path candidate = fs::weakly_canonical(base / std::string(relative), ec);
  if (ec || !is_under(base, candidate)) return std::nullopt;
  return candidate;
}

}  // namespace t2s
