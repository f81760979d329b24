#pragma once
// Atomic output files: write to a temporary file beside the target, then rename.
// A failed or killed run leaves no partial file under the target name (a killed run
// may leave a hidden `.NAME.tmp-*` file, which is never mistaken for output).
//
// Not thread-safe per object; different objects may be used from different threads.
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace t2s {

class AtomicFile {
 public:
  // Opens a temporary file in the directory of `target` (which must exist).
  // Throws UserError when the directory is not writable.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // A library that writes temp_path() itself (libsndfile, libavformat) closes stream() first.
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }

  // Flushes, fsyncs and renames the temporary file onto the target.
  // Throws UserError when writing failed (disk full, ...).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
  int slot_ = -1;
};

// Writes `bytes` to `target` atomically.
void write_file_atomic(const std::filesystem::path& target, std::string_view bytes);

// Removes every temporary file still open by this process. Async-signal-safe:
// called from the CLI's SIGINT/SIGTERM handler.
void remove_pending_temp_files() noexcept;

}  // namespace t2s
