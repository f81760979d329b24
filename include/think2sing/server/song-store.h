#pragma once
// The studio's songs and their runs. A song is an upload (audio + optional lyrics); each run is
// one run_animate into its own folder (workspace.h): run 1 reasons the motion subtitles
// (AGRA + Sing-CoT), later runs regenerate from subtitles edited on the page (no reasoning).
// Runs go through the bounded JobQueue; their state and per-stage progress are published on the
// song's EventStream and kept in the run folder's job.json, so a restarted server shows the
// songs, runs and errors of the last one. A failed run records its `error:` message and touches
// no other run's folder.
//
// Thread-safety: all members may be called from any thread.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/server/event-stream.h"
#include "think2sing/server/job-queue.h"
#include "think2sing/server/upload-sniffer.h"
#include "think2sing/server/workspace.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

struct StudioOptions {
  std::filesystem::path workspace = "think2sing-workspace";
  std::string model;            // empty = the default model (model/model-bundle.h)
  std::string device = "auto";  // run_animate's device
  int max_jobs = 1;             // runs at once
  int max_queued = 8;           // runs waiting; more are refused
};

// What a new song brings: files already written under the song's folder by the upload handler.
struct SongUpload {
  std::string name;                      // the client's file name, for display only
  std::filesystem::path audio;           // a file in the song folder
  AudioContainer container = AudioContainer::kWav;
  std::optional<std::string> lyrics;     // UTF-8 text
  std::string lyrics_extension = "txt";  // lrc, srt, txt
  std::optional<std::filesystem::path> vocals;  // the isolated vocal stem, a file in the song folder
  AudioContainer vocals_container = AudioContainer::kWav;
  std::optional<std::filesystem::path> avatar;  // the user's glTF/VRM avatar, a file in the song folder
};

class SongStore {
 public:
  // Opens (or creates) the workspace and loads the songs already in it.
  explicit SongStore(StudioOptions options);
  ~SongStore();  // closes every event stream; waits for running jobs to end

  const Workspace& workspace() const { return workspace_; }

  // A fresh song folder for an upload in progress; finish with add_song or discard_song.
  std::string reserve_song();
  void discard_song(const std::string& id);
  // Stores the upload and queues run 1. Returns false when the queue is full (the song is then
  // discarded). Throws UserError for an upload the store cannot keep.
  bool add_song(const std::string& id, const SongUpload& upload, bool video);

  // Queues a regenerate from `subtitles` (already validated by the caller). Returns the run
  // number, or nullopt when the queue is full. Throws UserError for an unknown song.
  std::optional<int> regenerate(const std::string& id, const std::vector<MotionSubtitle>& subtitles, int from, bool video);

  bool has_song(const std::string& id) const;
  // {"id", "name", "audio", "lyrics", "runs": [{"run", "kind", "state", "stage", "step", "total",
  //  "error", "from", "video", "files"}]}; nullopt for an unknown song.
  std::optional<nlohmann::json> song_json(const std::string& id) const;
  // Every song, newest first, without runs' details.
  nlohmann::json songs_json() const;
  // The motion subtitles a finished run used; nullopt when the song or run has none.
  std::optional<std::vector<MotionSubtitle>> run_subtitles(const std::string& id, int run) const;
  // The uploaded audio and its MIME type.
  std::optional<std::pair<std::filesystem::path, std::string>> audio_file(const std::string& id) const;
  // The song's event stream (shared: an open page may outlive a reload of the song list).
  std::shared_ptr<EventStream> events(const std::string& id) const;

  // {"running", "queued", "max_jobs", "max_queued"}.
  nlohmann::json queue_json() const;

 private:
  struct Run;
  struct Song;

  std::shared_ptr<Song> find(const std::string& id) const;
  std::optional<int> queue_run(const std::shared_ptr<Song>& song, std::optional<std::vector<MotionSubtitle>> edited,
                               int from, bool video);
  void execute(const std::shared_ptr<Song>& song, int run);
  void load_existing();

  StudioOptions options_;
  Workspace workspace_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Song>> songs_;
  JobQueue queue_;  // last: its destructor joins workers that use the members above
};

}  // namespace t2s
