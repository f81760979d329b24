#include "think2sing/server/song-store.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <system_error>
#include <tuple>

#include <fmt/format.h>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/io/json-integer.h"
#include "think2sing/io/text-file.h"
#include "think2sing/pipeline/animate-job.h"

namespace t2s {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
enum class RunState { kQueued, kRunning, kDone, kFailed };

const char* state_name(RunState s) {
  switch (s) {
    case RunState::kQueued: return "queued";
    case RunState::kRunning: return "running";
    case RunState::kDone: return "done";
    case RunState::kFailed: return "failed";
  }
  return "failed";
}

std::optional<RunState> parse_state(const std::string& s) {
  for (RunState r : {RunState::kQueued, RunState::kRunning, RunState::kDone, RunState::kFailed}) {
    if (s == state_name(r)) return r;
  }
  return std::nullopt;
}

// Published at most this often per run (the video stage reports every frame).
constexpr auto kProgressInterval = std::chrono::milliseconds(150);
// A regenerated run follows the regions the user edited more strongly: their guidance is raised by this.
constexpr double kEditedGuidanceBoost = 1.0;

// Whether `region` has other subtitles (times or text) in `a` than in `b`.
bool region_differs(const std::vector<MotionSubtitle>& a, const std::vector<MotionSubtitle>& b, Region region) {
  auto of = [region](const std::vector<MotionSubtitle>& v) {
    std::vector<std::tuple<long, long, std::string>> out;
    for (const auto& m : v)
      if (m.region == region) out.emplace_back(std::lround(m.start * 1000), std::lround(m.end * 1000), m.description);
    std::sort(out.begin(), out.end());
    return out;
  };
  return of(a) != of(b);
}
constexpr std::size_t kMaxSongJsonBytes = 1u << 20;

std::string file_head(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string head(kSniffBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  return head;
}
}  // namespace

struct SongStore::Run {
  int number = 0;
  std::string kind;  // animate, regenerate
  RunState state = RunState::kQueued;
  std::string stage;
  std::int64_t step = 0;
  std::int64_t total = 0;
  std::string error;  // "error: ..." when failed
  int from = 0;       // the run whose subtitles were edited (regenerate)
  bool video = true;
  std::vector<std::string> files;
  std::chrono::steady_clock::time_point last_progress{};

  json to_json() const {
    return {{"run", number}, {"kind", kind},   {"state", state_name(state)}, {"stage", stage}, {"step", step},
            {"total", total}, {"error", error}, {"from", from},               {"video", video}, {"files", files}};
  }
};

struct SongStore::Song {
  std::string id;
  fs::path dir;
  std::string name;
  std::string audio;   // file name in dir
  std::string lyrics;  // file name in dir, empty when none
  std::string vocals;  // the vocal stem's file name in dir, empty when none
  std::string avatar;  // the avatar's file name in dir, empty when none
  std::string mime;    // of the audio, from its bytes
  std::shared_ptr<EventStream> events = std::make_shared<EventStream>();
  mutable std::mutex mutex;  // guards runs
  std::vector<Run> runs;
};

SongStore::SongStore(StudioOptions options)
    : options_(std::move(options)), workspace_(options_.workspace), queue_(options_.max_jobs, options_.max_queued) {
  load_existing();
}

SongStore::~SongStore() {
  std::lock_guard lock(mutex_);
  for (auto& [id, song] : songs_) song->events->close();
}

std::string SongStore::reserve_song() { return workspace_.create_song(); }

void SongStore::discard_song(const std::string& id) {
  auto dir = workspace_.song_dir(id);
  if (!dir) return;
  {
    std::lock_guard lock(mutex_);
    songs_.erase(id);
  }
  std::error_code ec;
  fs::remove_all(*dir, ec);
}

bool SongStore::add_song(const std::string& id, const SongUpload& upload, bool video) {
  auto dir = workspace_.song_dir(id);
  if (!dir) throw InternalError("add_song: no reserved folder for song " + id);
  auto song = std::make_shared<Song>();
  song->id = id;
  song->dir = *dir;
  song->name = upload.name.empty() ? "song" : upload.name;
  song->audio = "audio." + std::string(audio_extension(upload.container));
  song->mime = std::string(audio_mime_type(upload.container));
  std::error_code ec;
  fs::rename(upload.audio, *dir / song->audio, ec);
  if (ec) throw UserError(fmt::format("cannot store the upload in '{}': {}", dir->string(), ec.message()));
  if (upload.vocals) {
    song->vocals = "vocals." + std::string(audio_extension(upload.vocals_container));
    fs::rename(*upload.vocals, *dir / song->vocals, ec);
    if (ec) throw UserError(fmt::format("cannot store the vocal stem in '{}': {}", dir->string(), ec.message()));
  }
  if (upload.avatar) {
    song->avatar = "avatar.glb";
    fs::rename(*upload.avatar, *dir / song->avatar, ec);
    if (ec) throw UserError(fmt::format("cannot store the avatar in '{}': {}", dir->string(), ec.message()));
  }
  if (upload.lyrics) {
    song->lyrics = "lyrics." + upload.lyrics_extension;
    write_file_atomic(*dir / song->lyrics, *upload.lyrics);
  }
  write_file_atomic(*dir / "song.json",
                    json{{"name", song->name}, {"audio", song->audio}, {"lyrics", song->lyrics}, {"vocals", song->vocals},
                         {"avatar", song->avatar}}.dump(2) + "\n");
  {
    std::lock_guard lock(mutex_);
    songs_[id] = song;
  }
  if (!queue_run(song, std::nullopt, 0, video)) {
    discard_song(id);
    return false;
  }
  return true;
}

std::optional<int> SongStore::regenerate(const std::string& id, const std::vector<MotionSubtitle>& subtitles, int from,
                                         bool video) {
  auto song = find(id);
  if (!song) throw UserError("no song " + id);
  return queue_run(song, subtitles, from, video);
}

std::optional<int> SongStore::queue_run(const std::shared_ptr<Song>& song, std::optional<std::vector<MotionSubtitle>> edited,
                                        int from, bool video) {
  Run run;
  run.kind = edited ? "regenerate" : "animate";
  run.from = from;
  run.video = video;
  {
    std::lock_guard lock(song->mutex);
    run.number = song->runs.empty() ? 1 : song->runs.back().number + 1;
    song->runs.push_back(run);
  }
  const int number = run.number;
  const fs::path dir = workspace_.run_dir(song->dir, number);
  auto forget = [&] {
    std::lock_guard lock(song->mutex);
    song->runs.erase(std::remove_if(song->runs.begin(), song->runs.end(), [&](const Run& r) { return r.number == number; }),
                     song->runs.end());
    std::error_code ec;
    fs::remove_all(dir, ec);
  };
  try {
    // The number is new, so anything in its folder is left over from a server that died while
    // creating it: start clean, so no stale file is served as this run's.
    fs::remove_all(dir);
    fs::create_directories(dir);
    if (edited) write_file_atomic(dir / "edited.srt", write_motion_subtitles(*edited));
    write_file_atomic(dir / "job.json", run.to_json().dump(2) + "\n");
  } catch (const std::exception& e) {
    forget();
    throw UserError(fmt::format("cannot write to the workspace '{}': {}", dir.string(), e.what()));
  }
  if (!queue_.submit([this, song, number] { execute(song, number); })) {
    forget();
    return std::nullopt;
  }
  song->events->publish("state", run.to_json());
  return number;
}

void SongStore::execute(const std::shared_ptr<Song>& song, int number) {
  const fs::path dir = workspace_.run_dir(song->dir, number);
  // Applies `change` to the run under the lock and returns its JSON.
  auto update = [&](auto&& change) {
    std::lock_guard lock(song->mutex);
    for (auto& r : song->runs) {
      if (r.number != number) continue;
      change(r);
      return r.to_json();
    }
    return json();
  };
  auto finish = [&](json state) {
    try {
      write_file_atomic(dir / "job.json", state.dump(2) + "\n");
    } catch (const Error& e) {
      log_warn("{}", e.what());
    }
    song->events->publish("state", state);
  };
  bool video = true;
  json state = update([&](Run& r) {
    r.state = RunState::kRunning;
    video = r.video;
  });
  finish(state);
  try {
    AnimateRequest request;
    request.audio = song->dir / song->audio;
    if (!song->lyrics.empty()) request.lyrics = song->dir / song->lyrics;
    if (!song->vocals.empty()) request.vocals = song->dir / song->vocals;
    if (!song->avatar.empty()) request.avatar = song->dir / song->avatar;
    if (fs::exists(dir / "edited.srt")) {
      request.subtitles = dir / "edited.srt";
      // the regions the user changed against the run they edited get more guidance
      int from = 0;
      update([&](Run& r) { from = r.from; });
      const fs::path before = workspace_.run_dir(song->dir, from) / "subtitles.srt";
      if (from > 0 && fs::exists(before)) {
        const auto old_subs = load_motion_subtitles(before), new_subs = load_motion_subtitles(request.subtitles);
        for (Region region : kAllRegions)
          if (region_differs(old_subs, new_subs, region))
            request.generate.region_guidance[static_cast<std::size_t>(region)] =
                request.generate.region_weight(static_cast<std::size_t>(region)) + kEditedGuidanceBoost;
      }
    }
    request.model = options_.model;
    request.device = options_.device;
    request.video = video;
    request.output_dir = dir;
    const AnimateResult result = run_animate(request, [&](const std::string& stage) -> Progress {
      song->events->publish("progress", update([&](Run& r) {
                              r.stage = stage;
                              r.step = 0;
                              r.total = 0;
                            }));
      return ProgressFn([&, stage](std::int64_t step, std::int64_t total, std::string_view) {
        const auto now = std::chrono::steady_clock::now();
        bool due = false;
        json j = update([&](Run& r) {
          r.step = step;
          r.total = total;
          due = step >= total || now - r.last_progress >= kProgressInterval;
          if (due) r.last_progress = now;
        });
        if (due) song->events->publish("progress", j);
      });
    });
    std::vector<std::string> files;
    for (const auto& f : result.files) files.push_back(f.filename().string());
    state = update([&](Run& r) {
      r.state = RunState::kDone;
      r.files = files;
    });
    log_info("song {} run {}: done ({:.1f} s of audio)", song->id, number, result.duration);
  } catch (const std::exception& e) {
    const bool user = dynamic_cast<const UserError*>(&e) != nullptr;
    // The page shows the message: name files relative to the song, not by server paths.
    std::string message = std::string(user ? "error: " : "error: internal: ") + e.what();
    const std::string prefix = song->dir.string() + "/";
    for (std::size_t at; (at = message.find(prefix)) != std::string::npos;) message.erase(at, prefix.size());
    log_warn("song {} run {}: {}", song->id, number, message);
    state = update([&](Run& r) {
      r.state = RunState::kFailed;
      r.error = message;
    });
  }
  finish(state);
}

std::shared_ptr<SongStore::Song> SongStore::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  auto it = songs_.find(id);
  return it == songs_.end() ? nullptr : it->second;
}

bool SongStore::has_song(const std::string& id) const { return find(id) != nullptr; }

std::optional<json> SongStore::song_json(const std::string& id) const {
  auto song = find(id);
  if (!song) return std::nullopt;
  json runs = json::array();
  {
    std::lock_guard lock(song->mutex);
    for (const auto& r : song->runs) runs.push_back(r.to_json());
  }
  return json{{"id", song->id}, {"name", song->name}, {"audio", song->audio}, {"lyrics", !song->lyrics.empty()}, {"vocals", !song->vocals.empty()}, {"avatar", !song->avatar.empty()}, {"runs", runs}};
}

json SongStore::songs_json() const {
  std::vector<std::pair<fs::file_time_type, json>> list;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, song] : songs_) {
      std::error_code ec;
      const auto t = fs::last_write_time(song->dir / "song.json", ec);
      std::lock_guard run_lock(song->mutex);
      list.push_back({t, {{"id", id}, {"name", song->name}, {"runs", song->runs.size()}}});
    }
  }
  std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  json out = json::array();
  for (auto& [t, j] : list) out.push_back(std::move(j));
  return out;
}

std::optional<std::vector<MotionSubtitle>> SongStore::run_subtitles(const std::string& id, int run) const {
  auto song = find(id);
  if (!song) return std::nullopt;
  {
    std::lock_guard lock(song->mutex);
    auto it = std::find_if(song->runs.begin(), song->runs.end(), [&](const Run& r) { return r.number == run; });
    if (it == song->runs.end() || it->state != RunState::kDone) return std::nullopt;
  }
  const fs::path srt = workspace_.run_dir(song->dir, run) / "subtitles.srt";
  if (!fs::exists(srt)) return std::nullopt;
  return load_motion_subtitles(srt);
}

std::optional<std::pair<fs::path, std::string>> SongStore::audio_file(const std::string& id) const {
  auto song = find(id);
  if (!song) return std::nullopt;
  return std::pair{song->dir / song->audio, song->mime};
}

std::shared_ptr<EventStream> SongStore::events(const std::string& id) const {
  auto song = find(id);
  return song ? song->events : nullptr;
}

json SongStore::queue_json() const {
  return {{"running", queue_.running()},
          {"queued", queue_.queued()},
          {"max_jobs", queue_.workers()},
          {"max_queued", queue_.max_queued()}};
}

void SongStore::load_existing() {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(workspace_.root() / "songs", ec)) {
    const std::string id = entry.path().filename().string();
    if (!Workspace::is_song_id(id) || !fs::is_regular_file(entry.path() / "song.json")) continue;
    try {
      const json meta = json::parse(read_text_file(entry.path() / "song.json", kMaxSongJsonBytes));
      auto song = std::make_shared<Song>();
      song->id = id;
      song->dir = entry.path();
      song->name = meta.value("name", "song");
      song->audio = meta.at("audio").get<std::string>();
      song->lyrics = meta.value("lyrics", "");
      song->vocals = meta.value("vocals", "");
      song->avatar = meta.value("avatar", "");
      if (!resolve_inside(song->dir, song->audio) || (!song->lyrics.empty() && !resolve_inside(song->dir, song->lyrics)) ||
          (!song->vocals.empty() && !resolve_inside(song->dir, song->vocals)) ||
          (!song->avatar.empty() && !resolve_inside(song->dir, song->avatar)))
        continue;
      const auto container = sniff_audio(file_head(song->dir / song->audio));
      if (!container) continue;
      song->mime = std::string(audio_mime_type(*container));
      for (const auto& run_entry : fs::directory_iterator(song->dir / "runs", ec)) {
        const fs::path job = run_entry.path() / "job.json";
        if (!fs::is_regular_file(job)) continue;
        const json j = json::parse(read_text_file(job, kMaxSongJsonBytes));
        Run r;
        const auto number = json_integer<int>(j.at("run"));
        if (!number) throw UserError(job.string() + ": 'run' must be an integer, got " + j.at("run").dump());
        r.number = *number;
        if (run_entry.path().filename() != std::to_string(r.number)) continue;
        r.kind = j.value("kind", "animate");
        r.state = parse_state(j.value("state", "failed")).value_or(RunState::kFailed);
        r.error = j.value("error", "");
        r.from = j.value("from", 0);
        r.video = j.value("video", true);
        r.files = j.value("files", std::vector<std::string>{});
        if (r.state == RunState::kQueued || r.state == RunState::kRunning) {
          r.state = RunState::kFailed;
          r.error = "error: interrupted: the server stopped before this run finished";
        }
        song->runs.push_back(std::move(r));
      }
      std::sort(song->runs.begin(), song->runs.end(), [](const Run& a, const Run& b) { return a.number < b.number; });
      songs_[id] = song;
    } catch (const std::exception& e) {
      log_warn("workspace: skipping song {}: {}", id, e.what());
    }
  }
}

}  // namespace t2s
