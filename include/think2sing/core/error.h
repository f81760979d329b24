#pragma once
// The one exception hierarchy of think2sing.
//
// UserError: the user can fix it (bad argument, unreadable or invalid input file).
//            The CLI prints `error: <message>` and exits with kExitUserError (2).
// InternalError: a bug or an environment failure the user cannot act on.
//            The CLI prints `error: internal: <message>` and exits with kExitInternalError (1).
//
// Throw where the problem is found; catch only at the edges (CLI main, HTTP handlers).
#include <stdexcept>
#include <string>

namespace t2s {

inline constexpr int kExitUserError = 2;
inline constexpr int kExitInternalError = 1;

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  virtual int exit_code() const noexcept = 0;
};

class UserError : public Error {
 public:
  explicit UserError(const std::string& message) : Error(message) {}
  int exit_code() const noexcept override { return kExitUserError; }
};

// A user error about one input file: the message always names the file.
//   InputError("song.wav", "file is empty") -> "cannot read 'song.wav': file is empty"
class InputError : public UserError {
 public:
  InputError(const std::string& path, const std::string& problem)
      : UserError("cannot read '" + path + "': " + problem), path_(path), problem_(problem) {}
  const std::string& path() const noexcept { return path_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string path_;
  std::string problem_;
};

// A capability declared in the CLI whose implementation has not been built yet.
class NotImplementedError : public UserError {
 public:
  explicit NotImplementedError(const std::string& what)
      : UserError(what + " is not built yet in this version of think2sing") {}
};

class InternalError : public Error {
 public:
  explicit InternalError(const std::string& message) : Error(message) {}
  int exit_code() const noexcept override { return kExitInternalError; }
};

}  // namespace t2s
