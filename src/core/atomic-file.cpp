#include "think2sing/core/atomic-file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

// A fixed table of pending temp paths that a signal handler can walk without locks.
constexpr int kSlots = 128;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<bool> used{false};
  std::atomic<bool> ready{false};
  char path[kPathMax];
};
std::array<Slot, kSlots> g_slots;
std::atomic<std::uint64_t> g_counter{0};

int register_temp(const std::string& path) {
  if (path.size() + 1 > kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[i].used.compare_exchange_strong(expected, true)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].ready = true;
      return i;
    }
  }
  return -1;
}

void unregister_temp(int slot) {
  if (slot < 0) return;
  g_slots[slot].ready = false;
  g_slots[slot].used = false;
}

// Temporary files left in `dir` by a killed run (kill -9 skips every cleanup): removed when the
// process that made them is gone (a live process's file, or a reused pid's, is left alone). Each
// directory is scanned once per process, so writing many files into one folder stays linear.
void remove_stale_temps(const std::filesystem::path& dir) {
  static std::mutex mutex;
  static std::set<std::string> scanned;
  std::error_code ec;
  {
    std::lock_guard lock(mutex);
    if (!scanned.insert(std::filesystem::absolute(dir, ec).lexically_normal().string()).second) return;
  }
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(".tmp-");
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    char* rest = nullptr;
    const long pid = std::strtol(name.c_str() + at + 5, &rest, 10);
    if (pid <= 0 || pid == ::getpid() || !rest || *rest != '-') continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      std::filesystem::remove(it->path(), rm);
    }
  }
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  auto dir = target_.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw UserError("cannot write '" + target_.string() + "': directory '" + dir.string() + "' does not exist");
  }
  remove_stale_temps(dir);
  temp_ = dir / ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                 std::to_string(g_counter++));
  slot_ = register_temp(temp_.string());
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    unregister_temp(slot_);
    slot_ = -1;
    throw UserError("cannot write '" + target_.string() + "': " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
  unregister_temp(slot_);
}

void AtomicFile::commit() {
  bool ok = true;
  if (out_.is_open()) {
    out_.flush();
    ok = static_cast<bool>(out_);
    out_.close();
    ok = ok && !out_.fail();
  }
  if (ok) {
    int fd = ::open(temp_.c_str(), O_RDONLY);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
  if (!ok || std::rename(temp_.c_str(), target_.c_str()) != 0) {
    int err = errno;
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    throw UserError("cannot write '" + target_.string() + "': " + (ok ? std::strerror(err) : "write failed (disk full?)"));
  }
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& target, std::string_view bytes) {
  AtomicFile file(target);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.commit();
}

void remove_pending_temp_files() noexcept {
  for (auto& slot : g_slots) {
    if (slot.used && slot.ready) ::unlink(slot.path);
  }
}

}  // namespace t2s
