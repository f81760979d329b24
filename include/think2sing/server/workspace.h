#pragma once
// The studio's folder on disk and the one place where a request's words become paths.
//
//   WORKSPACE/songs/<id>/song.json        name, audio and lyrics file names
//   WORKSPACE/songs/<id>/audio.<ext>      the upload (type sniffed, see upload-sniffer.h)
//   WORKSPACE/songs/<id>/lyrics.<ext>     optional
//   WORKSPACE/songs/<id>/runs/<n>/        one animate or regenerate run: run_animate's output
//                                         (+ edited.srt, the subtitles a regenerate started from)
//
// Song ids are made by the server (16 lowercase hex digits); run numbers are 1, 2, ... A name
// from a request is accepted only in those forms, and file names only from a fixed list, so no
// request reaches outside the workspace; resolve_inside() is the same rule for the page's static
// files (no "..", no absolute paths, the result must stay under its root after following links).
//
// Thread-safety: const functions are safe from any thread.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace t2s {

class Workspace {
 public:
  // Creates ROOT/songs when missing. Throws UserError when ROOT cannot be created.
  explicit Workspace(const std::filesystem::path& root);

  const std::filesystem::path& root() const { return root_; }

  // A fresh random song id whose folder does not exist yet (the folder is created).
  std::string create_song();

  // Song ids made by create_song(): 16 characters [0-9a-f].
  static bool is_song_id(std::string_view id);
  // The files of a run a request may fetch: run_animate's outputs and the edited subtitles.
  static bool is_run_file(std::string_view name);

  // Folders and files of a song; nullopt for a malformed id or a song that does not exist.
  std::optional<std::filesystem::path> song_dir(std::string_view id) const;
  std::filesystem::path run_dir(const std::filesystem::path& song, int run) const;
  std::optional<std::filesystem::path> run_file(std::string_view id, int run, std::string_view name) const;

 private:
  std::filesystem::path root_;  // canonical
};

// `relative` (a request path without its leading '/') under `root`, or nullopt when it is
// absolute, has a ".." or empty segment, a backslash or NUL, or resolves (through links) outside
// `root`. The file need not exist.
std::optional<std::filesystem::path> resolve_inside(const std::filesystem::path& root, std::string_view relative);

}  // namespace t2s
