#include "studio-routes.h"

#include <chrono>
#include <fstream>
#include <functional>
#include <memory>

#include <fmt/format.h>

#include "http-responses.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/io/text-file.h"
#include "think2sing/server/subtitle-json.h"
#include "think2sing/server/upload-sniffer.h"

namespace t2s::server {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kSong = "/api/songs/([0-9a-f]{16})";
constexpr std::size_t kMaxJsonBody = 4u << 20;
constexpr std::size_t kMaxFormField = 64;  // small fields of the upload form ("video")
constexpr auto kEventWait = std::chrono::milliseconds(1000);
constexpr int kKeepAliveEvery = 10;  // event waits between ": keep-alive" comments

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

// The edge where errors become responses.
Handler guarded(Handler handler) {
  return [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
    try {
      handler(req, res);
    } catch (const UserError& e) {
      send_error(res, 400, e.what());
    } catch (const std::exception& e) {
      log_warn("{} {}: {}", req.method, req.path, e.what());
      send_error(res, 500, std::string("internal: ") + e.what());
    }
  };
}

json parse_body(const httplib::Request& req) {
  if (req.body.size() > kMaxJsonBody) throw UserError("the request body is larger than 4 MB");
  try {
    return json::parse(req.body);
  } catch (const json::parse_error& e) {
    throw UserError(std::string("the request body is not JSON: ") + e.what());
  }
}

int run_number(const std::string& text) {
  if (text.empty() || text.size() > 6) return 0;
  return std::stoi(text);
}

// The clip length a finished run measured (seconds), or -1.
double run_duration(const SongStore& store, const std::string& id, int run) {
  auto path = store.workspace().run_file(id, run, "run.json");
  if (!path || !fs::is_regular_file(*path)) return -1.0;
  try {
    return json::parse(read_text_file(*path, 1u << 20)).value("duration_s", -1.0);
  } catch (const std::exception&) {
    return -1.0;
  }
}

void receive_song(const RouteContext& ctx, const std::string& id, const httplib::Request& req, httplib::Response& res,
                  const httplib::ContentReader& reader);

// POST /api/songs: multipart form with `audio` (required), `vocals` (the song's isolated vocal stem:
// the analysis listens to it, playback and video stay the mix), `avatar` (the user's glTF/VRM
// avatar, driven into each run's avatar.glb), `lyrics` and `video` ("0" = no preview.mp4),
// streamed to the song folder as it arrives.
void upload_song(const RouteContext& ctx, const httplib::Request& req, httplib::Response& res,
                 const httplib::ContentReader& reader) {
  if (!req.is_multipart_form_data()) {
    send_error(res, 400, "send the song as multipart/form-data with a file field 'audio' (and optional 'lyrics')");
    return;
  }
  SongStore& store = *ctx.store;
  const std::string id = store.reserve_song();
  try {
    receive_song(ctx, id, req, res, reader);
  } catch (...) {
    store.discard_song(id);
    throw;
  }
}

void receive_song(const RouteContext& ctx, const std::string& id, const httplib::Request& req, httplib::Response& res,
                  const httplib::ContentReader& reader) {
  SongStore& store = *ctx.store;
  const fs::path dir = *store.workspace().song_dir(id);
  // The file fields stream to files: the song, and optionally its isolated vocal stem and an avatar.
  struct AudioField {
    fs::path part;
    std::ofstream out;
    std::string name, head;
    std::size_t bytes = 0;
    bool present = false;
  };
  AudioField song_audio, vocals, avatar;
  song_audio.part = dir / ".audio.upload";
  vocals.part = dir / ".vocals.upload";
  avatar.part = dir / ".avatar.upload";
  std::string field, lyrics_name, lyrics, video = "1";
  bool has_lyrics = false;
  std::string too_large;
  AudioField* streaming = nullptr;
  const bool read = reader(
      [&](const httplib::MultipartFormData& f) {
        field = f.name;
        streaming = field == "audio" ? &song_audio : field == "vocals" ? &vocals : field == "avatar" ? &avatar : nullptr;
        if (streaming && streaming->present) {
          streaming = nullptr;  // a second file of a field is ignored, never appended to the first
          field.clear();
        } else if (streaming) {
          streaming->present = true;
          streaming->name = f.filename;
          streaming->out.open(streaming->part, std::ios::binary);
          if (!streaming->out) throw UserError("cannot write to the workspace '" + dir.string() + "'");
        } else if (field == "lyrics") {
          has_lyrics = true;
          lyrics_name = f.filename;
        } else if (field == "video") {
          video.clear();
        }
        return true;
      },
      [&](const char* data, std::size_t n) {
        if (streaming) {
          streaming->bytes += n;
          if (streaming->bytes > ctx.max_upload_bytes) {
            too_large = fmt::format("the {} is larger than the limit of {} MB (--max-upload-mb)",
                                    field == "audio" ? "audio" : field == "vocals" ? "vocal stem" : "avatar",
                                    ctx.max_upload_bytes >> 20);
            return false;
          }
          if (streaming->head.size() < kSniffBytes) streaming->head.append(data, std::min(n, kSniffBytes - streaming->head.size()));
          streaming->out.write(data, static_cast<std::streamsize>(n));
          return static_cast<bool>(streaming->out);
        }
        std::string* target = field == "lyrics" ? &lyrics : field == "video" ? &video : nullptr;
        if (!target) return true;  // unknown fields are ignored
        target->append(data, n);
        if (target->size() > (field == "lyrics" ? kMaxLyricsBytes : kMaxFormField)) {
          too_large = "the field '" + field + "' is too large (lyrics: at most 1 MB)";
          return false;
        }
        return true;
      });
  song_audio.out.close();
  vocals.out.close();
  avatar.out.close();
  auto refuse = [&](int status, const std::string& message) {
    store.discard_song(id);
    send_error(res, status, message);
  };
  if (!read) return refuse(!too_large.empty() || res.status == 413 ? 413 : 400,
                           too_large.empty() ? "the upload is too large or malformed" : too_large);
  if (!song_audio.present || song_audio.bytes == 0) return refuse(400, "the form has no file field 'audio'");
  const auto container = sniff_audio(song_audio.head);
  if (!container) return refuse(415, "'" + song_audio.name + "' is not WAV, FLAC, Ogg or MP3 audio (judged by its content)");
  SongUpload upload;
  upload.name = song_audio.name;
  upload.audio = song_audio.part;
  upload.container = *container;
  if (vocals.present && vocals.bytes > 0) {
    const auto stem = sniff_audio(vocals.head);
    if (!stem) return refuse(415, "the vocal stem '" + vocals.name + "' is not WAV, FLAC, Ogg or MP3 audio (judged by its content)");
    upload.vocals = vocals.part;
    upload.vocals_container = *stem;
  } else if (vocals.present) {
    std::error_code ec;
    fs::remove(vocals.part, ec);  // an empty file field: no stem
  }
  if (avatar.present && avatar.bytes > 0) {
    if (avatar.head.rfind("glTF", 0) != 0) return refuse(415, "the avatar '" + avatar.name + "' is not a glTF binary (.glb or .vrm)");
    upload.avatar = avatar.part;
  } else if (avatar.present) {
    std::error_code ec;
    fs::remove(avatar.part, ec);
  }
  if (has_lyrics && !trim(lyrics).empty()) {
    if (auto problem = lyrics_problem(lyrics)) return refuse(415, "the lyrics '" + lyrics_name + "' are " + *problem);
    upload.lyrics = lyrics;
    upload.lyrics_extension = std::string(lyrics_extension(lyrics_name));
  }
  if (!store.add_song(id, upload, trim(video) != "0"))
    return send_error(res, 503, "the job queue is full; try again when a job has finished");
  log_info("song {}: '{}' ({} bytes{}{}{})", id, song_audio.name, song_audio.bytes, upload.lyrics ? ", with lyrics" : "",
           upload.vocals ? ", with a vocal stem" : "", upload.avatar ? ", with an avatar" : "");
  send_json(res, 202, {{"id", id}, {"run", 1}});
}

// POST /api/songs/ID/runs {"subtitles": [...], "from": N, "video": bool}: regenerate.
void regenerate(const RouteContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const std::string id = req.matches[1];
  if (!ctx.store->has_song(id)) return send_error(res, 404, "no song " + id);
  const json body = parse_body(req);
  if (!body.is_object() || !body.contains("subtitles")) throw UserError("expected {\"subtitles\": [...], \"from\": run}");
  const auto subtitles = subtitles_from_json(body["subtitles"]);
  const int from = body.value("from", 0);
  const json verdict = validation_json(subtitles, run_duration(*ctx.store, id, from));
  if (!verdict["valid"].get<bool>()) {
    json out = verdict;
    out["error"] = "error: the edited motion subtitles are not valid";
    return send_json(res, 400, out);
  }
  auto run = ctx.store->regenerate(id, subtitles, from, body.value("video", true));
  if (!run) return send_error(res, 503, "the job queue is full; try again when a job has finished");
  send_json(res, 202, {{"id", id}, {"run", *run}});
}

// GET /api/songs/ID/events: the song's server-sent events until the client leaves.
void event_stream(const RouteContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const std::string id = req.matches[1];
  auto stream = ctx.store->events(id);
  if (!stream) return send_error(res, 404, "no song " + id);
  auto last = std::make_shared<std::uint64_t>(0);
  if (const std::string h = req.get_header_value("Last-Event-ID"); !h.empty() && h.size() < 20 &&
                                                                     h.find_first_not_of("0123456789") == std::string::npos)
    *last = std::stoull(h);
  auto idle = std::make_shared<int>(0);
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  const std::atomic<bool>* stopping = ctx.stopping;
  res.set_chunked_content_provider("text/event-stream", [stream, last, idle, stopping](std::size_t, httplib::DataSink& sink) {
    if (stopping->load() || stream->closed()) {
      sink.done();
      return true;
    }
    const auto events = stream->wait_after(*last, kEventWait);
    std::string out;
    for (const auto& e : events) {
      out += format_server_event(e);
      *last = e.id;
    }
    if (out.empty() && ++*idle >= kKeepAliveEvery) out = ": keep-alive\n\n";
    if (out.empty()) return true;
    *idle = 0;
    return sink.write(out.data(), out.size());
  });
}

}  // namespace

void add_api_routes(httplib::Server& svr, const RouteContext& ctx) {
  SongStore* const store = ctx.store;
  svr.Get("/api/status", guarded([store, ctx](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, {{"version", THINK2SING_VERSION},
                         {"page", ctx.page_built},
                         {"token_required", ctx.token_required},
                         {"max_upload_bytes", ctx.max_upload_bytes},
                         {"queue", store->queue_json()}});
  }));
  svr.Get("/api/vocabulary", guarded([](const httplib::Request&, httplib::Response& res) {
    static const json vocabulary = vocabulary_json();
    send_json(res, 200, vocabulary);
  }));
  svr.Post("/api/validate", guarded([](const httplib::Request& req, httplib::Response& res) {
    const json body = parse_body(req);
    if (!body.is_object() || !body.contains("subtitles")) throw UserError("expected {\"subtitles\": [...], \"duration\": s}");
    send_json(res, 200, validation_json(subtitles_from_json(body["subtitles"]), body.value("duration", -1.0)));
  }));
  svr.Get("/api/songs", guarded([store](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, store->songs_json());
  }));
  svr.Post("/api/songs", [ctx](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
    guarded([&](const httplib::Request& r, httplib::Response& s) { upload_song(ctx, r, s, reader); })(req, res);
  });
  svr.Get(kSong, guarded([store](const httplib::Request& req, httplib::Response& res) {
    auto song = store->song_json(req.matches[1]);
    if (!song) return send_error(res, 404, "no song " + std::string(req.matches[1]));
    send_json(res, 200, *song);
  }));
  svr.Get(std::string(kSong) + "/audio", guarded([store](const httplib::Request& req, httplib::Response& res) {
    auto audio = store->audio_file(req.matches[1]);
    if (!audio) return send_error(res, 404, "no song " + std::string(req.matches[1]));
    send_file(res, audio->first, audio->second);
  }));
  svr.Get(std::string(kSong) + "/events", guarded([ctx](const httplib::Request& req, httplib::Response& res) {
    event_stream(ctx, req, res);
  }));
  svr.Post(std::string(kSong) + "/runs", guarded([ctx](const httplib::Request& req, httplib::Response& res) {
    regenerate(ctx, req, res);
  }));
  svr.Get(std::string(kSong) + "/runs/([0-9]{1,6})/subtitles",
          guarded([store](const httplib::Request& req, httplib::Response& res) {
            auto subtitles = store->run_subtitles(req.matches[1], run_number(req.matches[2]));
            if (!subtitles) return send_error(res, 404, "no finished run " + std::string(req.matches[2]));
            send_json(res, 200, {{"subtitles", subtitles_to_json(*subtitles)},
                                 {"duration", run_duration(*store, req.matches[1], run_number(req.matches[2]))}});
          }));
  // Files of a run, by name from a fixed list; ?download=1 asks the browser to save it.
  svr.Get(std::string(kSong) + "/runs/([0-9]{1,6})/files/([A-Za-z0-9._-]{1,64})",
          guarded([store](const httplib::Request& req, httplib::Response& res) {
            const std::string id = req.matches[1], name = req.matches[3];
            const int run = run_number(req.matches[2]);
            auto file = store->workspace().run_file(id, run, name);
            if (!file) return send_error(res, Workspace::is_run_file(name) ? 404 : 400, "no such file: " + name);
            const std::string download = req.get_param_value("download") == "1" ? fmt::format("{}-run{}-{}", id, run, name) : "";
            send_file(res, *file, mime_type_for(*file), download);
          }));
}

}  // namespace t2s::server
