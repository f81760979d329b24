// The studio's HTTP API over real sockets (httplib::Client against a StudioServer on a free
// loopback port): what no request may do (leave the workspace, exceed the upload limit, skip the
// token), and that the server answers while a real animate job runs, queues or refuses jobs, and
// reports a failed job's error without touching earlier runs.
#include <gtest/gtest.h>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <set>
#include <sstream>
#include <thread>

#include "test-support.h"
#include "think2sing/server/studio-server.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

const fs::path kSong = fs::path(T2S_SOURCE_DIR) / "data" / "demo" / "daisy.flac";
const fs::path kLyrics = fs::path(T2S_SOURCE_DIR) / "data" / "demo" / "daisy.txt";

// A server on its own thread for the length of a test.
class RunningServer {
 public:
  // `keep`: reuse the workspace of an earlier server of the same name.
  explicit RunningServer(const std::string& name, ServerOptions o = {}, bool keep = false) {
    o.host = "127.0.0.1";
    o.port = 0;
    o.studio.workspace = keep ? test::scratch_path(name) : test::scratch_dir(name);
    workspace_ = o.studio.workspace;
    server_ = std::make_unique<StudioServer>(o);
    thread_ = std::thread([this] { server_->run(); });
    auto c = client();
    if (!o.token.empty()) c.set_bearer_token_auth(o.token.c_str());
    for (int i = 0; i < 500 && !c.Get("/api/status"); ++i) std::this_thread::sleep_for(10ms);
  }
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(60, 0);
    return c;
  }
  const fs::path& workspace() const { return workspace_; }

 private:
  fs::path workspace_;
  std::unique_ptr<StudioServer> server_;
  std::thread thread_;
};

httplib::MultipartFormDataItems song_form(const std::string& audio, const std::string& name, bool video = false) {
  return {{"audio", audio, name, "application/octet-stream"},
          {"lyrics", test::read_file(kLyrics), "daisy.txt", "text/plain"},
          {"video", video ? "1" : "0", "", ""}};
}

json body(const httplib::Result& r) { return json::parse(r->body); }

// Polls the song until run `run` leaves the queued/running states or `seconds` pass.
json wait_for_run(httplib::Client& c, const std::string& id, int run, int seconds = 300) {
  json song;
  for (int i = 0; i < seconds * 10; ++i) {
    auto r = c.Get(("/api/songs/" + id).c_str());
    if (r && r->status == 200) {
      song = body(r);
      for (const auto& e : song["runs"]) {
        if (e["run"] == run && e["state"] != "queued" && e["state"] != "running") return e;
      }
    }
    std::this_thread::sleep_for(100ms);
  }
  return json{{"state", "timeout"}, {"song", song}};
}

TEST(ServerApi, TraversalNeverLeavesTheWorkspace) {
  // a built page at DIR/web, a secret beside it, another in the workspace
  const fs::path outside = test::scratch_dir("server-api-traversal-web");
  fs::create_directories(outside / "web" / "assets");
  test::write_file(outside / "web" / "index.html", "<!doctype html><title>studio</title>");
  test::write_file(outside / "secret.txt", "TOP-SECRET-CONTENT");
  ServerOptions o;
  o.web = outside / "web";
  RunningServer s("server-api-traversal", o);
  test::write_file(s.workspace() / "secret.txt", "TOP-SECRET-CONTENT");
  auto c = s.client();
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<title>studio</title>"), std::string::npos);
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("script-src 'self'"), std::string::npos);
  EXPECT_EQ(page->get_header_value("X-Content-Type-Options"), "nosniff");
  for (const char* path : {"/../secret.txt", "/%2e%2e/secret.txt", "/%2e%2e%2fsecret.txt", "/..%2fsecret.txt",
                           "/api/songs/..%2f..%2fsecret.txt", "/api/songs/%2e%2e%2f%2e%2e%2fsecret.txt",
                           "/api/songs/0123456789abcdef/runs/1/files/..%2f..%2f..%2f..%2fsecret.txt",
                           "/api/songs/0123456789abcdef/runs/1/files/%2fetc%2fpasswd", "//etc/passwd",
                           "/%2fetc%2fpasswd", "/api/songs/%2fetc%2fpasswd/audio", "/etc/passwd", "/assets/../../secret.txt"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_TRUE(r->status == 400 || r->status == 404) << path << " -> " << r->status << " " << r->body;
    EXPECT_EQ(r->body.find("TOP-SECRET"), std::string::npos) << path;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << path;
  }
  // a real song's folder is not reachable through a run file either
  auto up = c.Post("/api/songs", song_form(test::read_file(kSong), "daisy.flac"));
  ASSERT_TRUE(up);
  ASSERT_EQ(up->status, 202) << up->body;
  const std::string id = body(up)["id"];
  for (const std::string& path : {"/api/songs/" + id + "/runs/1/files/..%2f..%2fsong.json",
                                 "/api/songs/" + id + "/runs/1/files/song.json", "/api/songs/" + id + "/../../secret.txt"}) {
    auto r = c.Get(path.c_str());
    ASSERT_TRUE(r);
    EXPECT_TRUE(r->status == 400 || r->status == 404) << path << " -> " << r->status;
  }
  wait_for_run(c, id, 1);
}

TEST(ServerApi, OversizeUploadIs413AndLeavesNothing) {
  ServerOptions o;
  o.max_upload_bytes = 1u << 20;  // --max-upload-mb 1
  RunningServer s("server-api-oversize", o);
  auto c = s.client();
  std::string big = test::read_file(kSong);  // FLAC header, then padding to 1.5 MB
  big.resize(3u << 19, '\0');
  auto r = c.Post("/api/songs", song_form(big, "big.flac"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413) << r->body;
  EXPECT_NE(r->body.find("error: "), std::string::npos) << r->body;
  // far beyond the limit: refused from the Content-Length
  big.resize(8u << 20, '\0');
  r = c.Post("/api/songs", song_form(big, "bigger.flac"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413) << r->body;
  EXPECT_TRUE(fs::is_empty(s.workspace() / "songs"));
}

TEST(ServerApi, UploadTypeIsSniffedNotTakenFromTheName) {
  RunningServer s("server-api-sniff");
  auto c = s.client();
  auto r = c.Post("/api/songs", song_form("<?php system($_GET['x']); ?> this is no audio", "song.mp3"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415) << r->body;
  httplib::MultipartFormDataItems latin1 = {{"audio", test::read_file(kSong), "daisy.flac", "audio/flac"},
                                            {"lyrics", "Caf\xE9 au lait", "lyrics.txt", "text/plain"}};
  r = c.Post("/api/songs", latin1);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415) << r->body;
  EXPECT_NE(r->body.find("UTF-8"), std::string::npos) << r->body;
  EXPECT_TRUE(fs::is_empty(s.workspace() / "songs"));
}

// Issue 19.1: the studio upload takes the song's vocal stem; the analysis listens to it, the song
// stays what is played. A stem that is not audio is refused before anything is stored.
TEST(ServerApi, AVocalStemIsWhatTheAnalysisHears) {
  RunningServer s("server-api-vocals");
  auto c = s.client();
  auto form = song_form(test::read_file(kSong), "daisy.flac");
  form.push_back({"vocals", "not audio at all", "vocals.wav", "audio/wav"});
  auto r = c.Post("/api/songs", form);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415) << r->body;
  EXPECT_NE(r->body.find("vocal stem"), std::string::npos) << r->body;
  EXPECT_TRUE(fs::is_empty(s.workspace() / "songs"));

  form.back() = {"vocals", test::read_file(kSong), "daisy-vocals.flac", "audio/flac"};
  r = c.Post("/api/songs", form);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = body(r)["id"];
  ASSERT_EQ(wait_for_run(c, id, 1)["state"], "done");
  const fs::path song = s.workspace() / "songs" / id;
  EXPECT_TRUE(fs::exists(song / "vocals.flac"));
  EXPECT_FALSE(fs::exists(song / ".vocals.upload"));
  const json analysis = json::parse(test::read_file(song / "runs" / "1" / "analysis.json"));
  EXPECT_EQ(analysis["vocals"]["source"], "stem") << analysis["vocals"].dump();
  EXPECT_EQ(fs::path(analysis["vocals"]["path"].get<std::string>()).filename(), "vocals.flac");
  auto listed = c.Get(("/api/songs/" + id).c_str());
  ASSERT_TRUE(listed);
  EXPECT_EQ(body(listed)["vocals"], true);
}

TEST(ServerApi, TokenIsRequiredOnEveryRequestWhenSet) {
  ServerOptions o;
  o.token = "s3cret-token";
  RunningServer s("server-api-token", o);
  auto c = s.client();
  for (const char* path : {"/", "/index.html", "/api/status", "/api/vocabulary", "/api/songs", "/api/songs/0123456789abcdef/events"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
  }
  auto r = c.Post("/api/songs", song_form(test::read_file(kSong), "daisy.flac"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  c.set_bearer_token_auth("wrong-token");
  r = c.Get("/api/status");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  c.set_bearer_token_auth("s3cret-token");
  r = c.Get("/api/status");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_TRUE(body(r)["token_required"].get<bool>());
  // the page's way: ?token= once, then the cookie
  auto plain = s.client();
  r = plain.Get("/api/status?token=s3cret-token");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  const std::string cookie = r->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("t2s_token=s3cret-token"), std::string::npos) << cookie;
  r = plain.Get("/api/status", {{"Cookie", "t2s_token=s3cret-token"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  r = plain.Get("/api/status", {{"Cookie", "t2s_token=guess"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
}

TEST(ServerApi, ForeignHostHeaderAndCrossSitePostsAreRefused) {
  RunningServer s("server-api-host");
  auto c = s.client();
  auto r = c.Get("/api/status", {{"Host", "attacker.example"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  // a form on another site posting a song through the user's browser
  r = c.Post("/api/songs", {{"Origin", "https://attacker.example"}}, song_form(test::read_file(kSong), "daisy.flac"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_TRUE(fs::is_empty(s.workspace() / "songs"));
  r = c.Post("/api/validate", {{"Sec-Fetch-Site", "cross-site"}}, R"({"subtitles": []})", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
}

TEST(ServerApi, WithoutThePageTheApiStillWorks) {
  RunningServer s("server-api-no-page");
  auto c = s.client();
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("The page is not built"), std::string::npos);
  auto asset = c.Get("/assets/index.js");
  ASSERT_TRUE(asset);
  EXPECT_EQ(asset->status, 404);
  auto status = c.Get("/api/status");
  ASSERT_TRUE(status);
  ASSERT_EQ(status->status, 200);
  EXPECT_FALSE(body(status)["page"].get<bool>());
  auto unknown = c.Get("/api/nothing-here");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(body(unknown)["error"].get<std::string>().rfind("error: ", 0), 0u);
}

TEST(ServerApi, VocabularyAndValidation) {
  RunningServer s("server-api-validate");
  auto c = s.client();
  auto r = c.Get("/api/vocabulary");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_FALSE(body(r)["mouth"].empty());
  const json edit = {{"duration", 10.0},
                     {"subtitles", json::array({{{"start", 1.0}, {"end", 0.5}, {"region", "mouth"}, {"description", "smile strongly"}}})}};
  r = c.Post("/api/validate", edit.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json v = body(r);
  EXPECT_FALSE(v["valid"].get<bool>());
  ASSERT_FALSE(v["issues"].empty());
  EXPECT_EQ(v["issues"][0]["index"], 0);
  r = c.Post("/api/validate", "{not json", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(body(r)["error"].get<std::string>().find("error: "), std::string::npos);
}

TEST(ServerApi, AnswersFiftyConcurrentStatusRequestsDuringARunningJobAndQueuesTheRest) {
  ServerOptions o;
  o.studio.max_jobs = 1;
  o.studio.max_queued = 0;
  RunningServer s("server-api-concurrent", o);
  auto c = s.client();
  auto up = c.Post("/api/songs", song_form(test::read_file(kSong), "daisy.flac"));
  ASSERT_TRUE(up);
  ASSERT_EQ(up->status, 202) << up->body;
  const std::string id = body(up)["id"];
  const std::string status_path = "/api/songs/" + id;
  // wait until the job is running
  bool running = false;
  for (int i = 0; i < 3000 && !running; ++i) {
    auto r = c.Get(status_path.c_str());
    running = r && r->status == 200 && body(r)["runs"][0]["state"] == "running";
    if (!running) std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(running);
  std::atomic<int> answered{0};
  std::vector<std::thread> clients;
  for (int i = 0; i < 50; ++i) {
    clients.emplace_back([&] {
      auto mine = s.client();
      auto r = mine.Get(status_path.c_str());
      if (r && r->status == 200 && body(r)["id"] == id) ++answered;
    });
  }
  // with one worker and no queue, a second song is refused while the first runs
  auto second = c.Post("/api/songs", song_form(test::read_file(kSong), "again.flac"));
  for (auto& t : clients) t.join();
  EXPECT_EQ(answered.load(), 50);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 503) << second->body;

  const json run = wait_for_run(c, id, 1);
  ASSERT_EQ(run["state"], "done") << run.dump();
  for (const char* f : {"motion.npz", "head.glb", "livelink.csv", "subtitles.srt"}) {
    auto r = c.Get((status_path + "/runs/1/files/" + f).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << f;
    EXPECT_GT(r->body.size(), 100u) << f;
  }
  auto subs = c.Get((status_path + "/runs/1/subtitles").c_str());
  ASSERT_TRUE(subs);
  ASSERT_EQ(subs->status, 200);
  EXPECT_FALSE(body(subs)["subtitles"].empty());
  EXPECT_NEAR(body(subs)["duration"].get<double>(), 19.18, 0.1);
  // the audio, with a Range request as <audio> makes them
  auto part = c.Get((status_path + "/audio").c_str(), {{"Range", "bytes=0-3"}});
  ASSERT_TRUE(part);
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->body, "fLaC");
}

// Parsed "id/event/data" blocks of a text/event-stream.
struct StreamedEvent {
  std::uint64_t id = 0;
  std::string type;
  json data;
};
std::vector<StreamedEvent> parse_events(const std::string& text) {
  std::vector<StreamedEvent> out;
  std::size_t pos = 0;
  for (std::size_t end; (end = text.find("\n\n", pos)) != std::string::npos; pos = end + 2) {
    StreamedEvent e;
    std::istringstream block(text.substr(pos, end - pos));
    for (std::string line; std::getline(block, line);) {
      if (line.rfind("id: ", 0) == 0) e.id = std::stoull(line.substr(4));
      if (line.rfind("event: ", 0) == 0) e.type = line.substr(7);
      if (line.rfind("data: ", 0) == 0) e.data = json::parse(line.substr(6));
    }
    if (!e.type.empty()) out.push_back(std::move(e));
  }
  return out;
}

TEST(ServerApi, EventsStreamTheRunsStatesAndProgress) {
  RunningServer s("server-api-events");
  auto c = s.client();
  auto up = c.Post("/api/songs", song_form(test::read_file(kSong), "daisy.flac"));
  ASSERT_TRUE(up);
  ASSERT_EQ(up->status, 202);
  const std::string events_path = "/api/songs/" + std::string(body(up)["id"]) + "/events";
  std::string text;
  auto r = c.Get(events_path.c_str(), [&](const char* data, std::size_t n) {
    text.append(data, n);
    return text.find("\"state\":\"done\"") == std::string::npos && text.find("\"state\":\"failed\"") == std::string::npos;
  });
  const auto events = parse_events(text);
  ASSERT_FALSE(events.empty()) << text;
  EXPECT_EQ(events.front().type, "state");
  EXPECT_EQ(events.front().data["state"], "queued");
  EXPECT_EQ(events.back().type, "state");
  EXPECT_EQ(events.back().data["state"], "done") << text;
  std::set<std::string> stages;
  bool generate_steps = false;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (i) {
      EXPECT_EQ(events[i].id, events[i - 1].id + 1);
    }
    if (events[i].type != "progress") continue;
    stages.insert(events[i].data["stage"].get<std::string>());
    generate_steps |= events[i].data["stage"] == "generate" && events[i].data["step"].get<int>() > 0 &&
                      events[i].data["total"].get<int>() > 0;
  }
  for (const char* stage : {"analyze", "subtitles", "generate", "export"}) EXPECT_TRUE(stages.count(stage)) << stage;
  EXPECT_FALSE(stages.count("video")) << "the form asked for no video";
  EXPECT_TRUE(generate_steps) << text;

  // a page that reconnects with Last-Event-ID gets only what it missed
  std::string rest;
  c.Get(events_path.c_str(), {{"Last-Event-ID", std::to_string(events.back().id - 1)}}, [&](const char* data, std::size_t n) {
    rest.append(data, n);
    return rest.find("\n\n") == std::string::npos;
  });
  const auto resumed = parse_events(rest);
  ASSERT_EQ(resumed.size(), 1u) << rest;
  EXPECT_EQ(resumed[0].id, events.back().id);
}

TEST(ServerApi, FailedJobReportsItsErrorAndKeepsEarlierRuns) {
  RunningServer s("server-api-failed");
  auto c = s.client();
  // a WAV header with nothing decodable after it: accepted as audio, refused by the decoder
  auto up = c.Post("/api/songs", song_form(std::string("RIFF\x24\x08\x00\x00WAVEfmt junkjunkjunk", 28), "broken.wav"));
  ASSERT_TRUE(up);
  ASSERT_EQ(up->status, 202) << up->body;
  const std::string id = body(up)["id"];
  const json run = wait_for_run(c, id, 1);
  EXPECT_EQ(run["state"], "failed") << run.dump();
  EXPECT_EQ(run["error"].get<std::string>().rfind("error: ", 0), 0u) << run.dump();
  EXPECT_FALSE(fs::exists(s.workspace() / "songs" / id / "runs" / "1" / "run.json"));

  // a good song, then a regenerate that fails (the subtitles pass the validator but the
  // song's audio has gone): run 1 stays as it was
  auto good = c.Post("/api/songs", song_form(test::read_file(kSong), "daisy.flac"));
  ASSERT_TRUE(good);
  ASSERT_EQ(good->status, 202);
  const std::string gid = body(good)["id"];
  ASSERT_EQ(wait_for_run(c, gid, 1)["state"], "done");
  const fs::path run1 = s.workspace() / "songs" / gid / "runs" / "1";
  const std::string motion = test::read_file(run1 / "motion.npz");
  auto subs = c.Get(("/api/songs/" + gid + "/runs/1/subtitles").c_str());
  ASSERT_TRUE(subs);
  fs::remove(s.workspace() / "songs" / gid / "audio.flac");
  const json request = {{"subtitles", body(subs)["subtitles"]}, {"from", 1}, {"video", false}};
  auto regen = c.Post(("/api/songs/" + gid + "/runs").c_str(), request.dump(), "application/json");
  ASSERT_TRUE(regen);
  ASSERT_EQ(regen->status, 202) << regen->body;
  EXPECT_EQ(body(regen)["run"], 2);
  const json failed = wait_for_run(c, gid, 2);
  EXPECT_EQ(failed["state"], "failed") << failed.dump();
  EXPECT_EQ(failed["error"].get<std::string>().rfind("error: ", 0), 0u);
  EXPECT_EQ(test::read_file(run1 / "motion.npz"), motion);
  auto r = c.Get(("/api/songs/" + gid + "/runs/1/files/head.glb").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST(ServerApi, InvalidEditIsRefusedWithTheValidatorsIssues) {
  RunningServer s("server-api-invalid-edit");
  auto c = s.client();
  auto up = c.Post("/api/songs", song_form(test::read_file(kSong), "daisy.flac"));
  ASSERT_TRUE(up);
  const std::string id = body(up)["id"];
  ASSERT_EQ(wait_for_run(c, id, 1)["state"], "done");
  const json request = {{"subtitles", json::array({{{"start", 2.0}, {"end", 3.0}, {"region", "mouth"}, {"description", "grin madly"}}})},
                        {"from", 1}};
  auto r = c.Post(("/api/songs/" + id + "/runs").c_str(), request.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  const json b = body(r);
  ASSERT_FALSE(b["issues"].empty()) << r->body;
  EXPECT_EQ(b["issues"][0]["code"], "vocabulary");
  EXPECT_EQ(body(c.Get(("/api/songs/" + id).c_str()))["runs"].size(), 1u);
}

TEST(ServerApi, ARestartedServerShowsTheSongsAndRunsOfTheLastOne) {
  std::string id;
  {
    RunningServer s("server-api-restart");
    auto c = s.client();
    auto up = c.Post("/api/songs", song_form(test::read_file(kSong), "daisy.flac"));
    ASSERT_TRUE(up);
    ASSERT_EQ(up->status, 202);
    id = body(up)["id"];
    ASSERT_EQ(wait_for_run(c, id, 1)["state"], "done");
    // a run that was running when the server died, as its job.json says
    const fs::path dead = s.workspace() / "songs" / id / "runs" / "2";
    fs::create_directories(dead);
    test::write_file(dead / "job.json", R"({"run": 2, "kind": "regenerate", "state": "running", "from": 1})");
  }
  RunningServer s("server-api-restart", {}, true);
  auto c = s.client();
  auto list = c.Get("/api/songs");
  ASSERT_TRUE(list);
  ASSERT_EQ(body(list).size(), 1u);
  EXPECT_EQ(body(list)[0]["id"], id);
  const json song = body(c.Get(("/api/songs/" + id).c_str()));
  ASSERT_EQ(song["runs"].size(), 2u) << song.dump();
  EXPECT_EQ(song["runs"][0]["state"], "done");
  EXPECT_EQ(song["runs"][1]["state"], "failed");
  EXPECT_NE(song["runs"][1]["error"].get<std::string>().find("interrupted"), std::string::npos);
  auto glb = c.Get(("/api/songs/" + id + "/runs/1/files/head.glb").c_str());
  ASSERT_TRUE(glb);
  EXPECT_EQ(glb->status, 200);
  auto audio = c.Get(("/api/songs/" + id + "/audio").c_str());
  ASSERT_TRUE(audio);
  EXPECT_EQ(audio->get_header_value("Content-Type"), "audio/flac");
}

}  // namespace
}  // namespace t2s
