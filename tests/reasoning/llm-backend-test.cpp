// The LLM backend of Sing-CoT against a scripted OpenAI-compatible server on 127.0.0.1 (real
// sockets): a good answer passes round 1; a malformed answer, an unknown region and overlapping
// events fail validation and the feedback of round 2 names the problem; timeouts and 500s are
// retried and then fall back to the offline reasoner with a warning; a cached rerun sends nothing;
// headers trickled forever stop at the overall deadline.
#include <gtest/gtest.h>

#if defined(CPPHTTPLIB_OPENSSL_SUPPORT)
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>

#include "think2sing/reasoning/llm-reasoner.h"
#include "test-support.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

// Which Sing-CoT step a request is: the first line of the user prompt names it.
std::string step_of(const nlohmann::json& body) {
  const std::string user = body["messages"].back()["content"].get<std::string>();
  for (const char* s : {"Lyrics2Emo", "Emo2Subs", "Phrasing", "Validation"})
    if (user.substr(0, user.find('\n')).find(s) != std::string::npos) return s;
  return "?";
}

std::string completion(const std::string& content) {
  return nlohmann::json({{"choices", {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", content}}}}}}}).dump();
}

const char* kEmotions = R"({"song_emotion": "joyful", "lines": [{"line": 1, "emotion": "joyful"}, {"line": 2, "emotion": "joyful"}]})";
const char* kGood = R"({"subtitles": [
  {"line": 1, "region": "mouth", "start": 0.5, "end": 3.0, "description": "smile slightly"},
  {"line": 1, "region": "eyebrows", "start": 0.6, "end": 2.0, "description": "raise slightly"},
  {"line": 2, "region": "neck", "start": 3.5, "end": 6.0, "description": "The head sways to the rhythm"}]})";
const char* kJudgePass = R"({"score": 0.9, "pass": true, "problems": []})";

// A scripted server: `script(step, emo2subs_round)` gives the content of each answer.
class ScriptedServer {
 public:
  using Script = std::function<std::string(const std::string& step, int round)>;
  explicit ScriptedServer(Script script, int status = 200, double delay_s = 0.0) : script_(std::move(script)) {
    server_.Post("/v1/chat/completions", [this, status, delay_s](const httplib::Request& req, httplib::Response& res) {
      const auto body = nlohmann::json::parse(req.body);
      const std::string step = step_of(body);
      int round;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        requests_.push_back({step, body});
        if (step == "Emo2Subs") ++emo2subs_;
        round = emo2subs_;
      }
      if (delay_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
      res.status = status;
      if (status != 200) {
        res.set_content(R"({"error": {"message": "scripted failure"}})", "application/json");
        return;
      }
      res.set_content(completion(script_(step, round)), "application/json");
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ~ScriptedServer() {
    server_.stop();
    thread_.join();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_.size();
  }
  // The user prompt of the `n`-th (0-based) request for `step`.
  std::string prompt(const std::string& step, int n) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [s, body] : requests_)
      if (s == step && n-- == 0) return body["messages"].back()["content"].get<std::string>();
    return "";
  }
  nlohmann::json first_body() {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_.empty() ? nlohmann::json() : requests_.front().second;
  }

 private:
  Script script_;
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::pair<std::string, nlohmann::json>> requests_;
  int emo2subs_ = 0;
};

SingCotInput song() {
  SingCotInput in;
  in.duration = 7.0;
  AnalyzedLine a, b;
  a.start = 0.5, a.end = 3.0, a.text = "i am so happy tonight";
  b.start = 3.5, b.end = 6.0, b.text = "dance with me";
  in.lines = {a, b};
  return in;
}

LlmConfig config_for(const ScriptedServer& server, const std::string& cache_name) {
  LlmConfig c;
  c.url = server.url();
  c.model = "scripted";
  c.api_key = "k";
  c.request_timeout_s = 5.0;
  c.deadline_s = 30.0;
  c.backoff_s = 0.01;
  c.max_retries = 2;
  if (!cache_name.empty()) c.cache = test::scratch_dir("llm-cache-" + cache_name) / "cache.sqlite";
  return c;
}

SingCotResult run_llm(ScriptedServer& server, LlmConfig config, LlmClient** out_client = nullptr) {
  static std::unique_ptr<LlmClient> client;
  client = std::make_unique<LlmClient>(std::move(config));
  if (out_client) *out_client = client.get();
  auto backend = make_llm_reasoner(*client);
  SingCotOptions options;
  options.retrieval = RetrievalMode::kNone;
  return run_sing_cot(song(), nullptr, *backend, options);
}

// Round 1 answers `bad` (steps 2 and 3), later rounds the good answer.
ScriptedServer::Script bad_then_good(std::string bad) {
  return [bad](const std::string& step, int round) -> std::string {
    if (step == "Lyrics2Emo") return kEmotions;
    if (step == "Validation") return kJudgePass;
    return round <= 1 ? bad : kGood;
  };
}

TEST(LlmBackend, GoodAnswerPassesInRoundOne) {
  ScriptedServer server(bad_then_good(kGood));
  LlmClient* client = nullptr;
  auto r = run_llm(server, config_for(server, ""), &client);
  EXPECT_EQ(r.backend, "llm");
  EXPECT_EQ(r.passed_round, 1);
  EXPECT_EQ(r.subtitles.size(), 3u);
  EXPECT_EQ(r.emotion.song, Emotion::kJoyful);
  EXPECT_EQ(server.count(), 4u);  // one request per step
  const auto body = server.first_body();
  EXPECT_EQ(body["model"], "scripted");
  EXPECT_EQ(body["response_format"]["type"], "json_object");
  EXPECT_EQ(body["messages"][0]["role"], "system");
  // The validation prompt carries the curated negative examples.
  EXPECT_NE(server.prompt("Validation", 0).find("Negative examples"), std::string::npos);
  EXPECT_EQ(r.trace["rounds"][0]["steps"].size(), 5u);  // lyrics2emo, agra, emo2subs, refine, validate
}

TEST(LlmBackend, MalformedAnswerIsNamedInTheNextRound) {
  ScriptedServer server(bad_then_good("Sure! Here are some lovely subtitles for your song."));
  auto r = run_llm(server, config_for(server, ""));
  EXPECT_EQ(r.passed_round, 2);
  EXPECT_EQ(server.prompt("Emo2Subs", 0).find("not a JSON object"), std::string::npos);
  EXPECT_NE(server.prompt("Emo2Subs", 1).find("not a JSON object"), std::string::npos) << server.prompt("Emo2Subs", 1);
}

TEST(LlmBackend, UnknownRegionIsNamedInTheNextRound) {
  ScriptedServer server(bad_then_good(
      R"(```json
{"subtitles": [{"line": 1, "region": "nose", "start": 0.5, "end": 2.0, "description": "wrinkle"}]}
```)"));
  auto r = run_llm(server, config_for(server, ""));
  EXPECT_EQ(r.passed_round, 2);
  EXPECT_NE(server.prompt("Emo2Subs", 1).find("unknown region 'nose'"), std::string::npos) << server.prompt("Emo2Subs", 1);
}

TEST(LlmBackend, OverlappingEventsAreNamedInTheNextRound) {
  ScriptedServer server(bad_then_good(R"({"subtitles": [
      {"line": 1, "region": "mouth", "start": 0.5, "end": 2.0, "description": "smile slightly"},
      {"line": 1, "region": "mouth", "start": 1.5, "end": 2.8, "description": "smile with closed lips slightly"}]})"));
  auto r = run_llm(server, config_for(server, ""));
  EXPECT_EQ(r.passed_round, 2);
  const std::string fb = server.prompt("Emo2Subs", 1);
  EXPECT_NE(fb.find("overlap"), std::string::npos) << fb;
  EXPECT_NE(server.prompt("Lyrics2Emo", 1).find("overlap"), std::string::npos);  // feedback reaches step 1 too
}

TEST(LlmBackend, ServerErrorsAreRetriedThenFallBackOffline) {
  ScriptedServer server(bad_then_good(kGood), 500);
  auto r = run_llm(server, config_for(server, ""));
  EXPECT_EQ(server.count(), 3u);  // first try + 2 retries
  EXPECT_EQ(r.backend, "offline (fallback from llm)");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("HTTP 500"), std::string::npos) << r.warnings[0];
  EXPECT_GT(r.passed_round, 0);
}

TEST(LlmBackend, TimeoutsAreRetriedThenFallBackOffline) {
  ScriptedServer server(bad_then_good(kGood), 200, 1.0);
  auto config = config_for(server, "");
  config.request_timeout_s = 0.2;
  config.max_retries = 1;
  auto r = run_llm(server, config);
  EXPECT_EQ(server.count(), 2u);
  EXPECT_EQ(r.backend, "offline (fallback from llm)");
  ASSERT_EQ(r.warnings.size(), 1u);
}

TEST(LlmBackend, CachedRerunSendsNoRequest) {
  ScriptedServer server(bad_then_good("not json at all"));
  auto config = config_for(server, "rerun");
  LlmClient* client = nullptr;
  auto first = run_llm(server, config, &client);
  const std::size_t sent = server.count();
  EXPECT_EQ(client->cache_hits(), 0);
  EXPECT_GT(sent, 0u);
  auto second = run_llm(server, config, &client);
  EXPECT_EQ(server.count(), sent);
  EXPECT_EQ(client->requests_sent(), 0);
  EXPECT_EQ(static_cast<std::size_t>(client->cache_hits()), sent);
  EXPECT_EQ(write_motion_subtitles(first.subtitles), write_motion_subtitles(second.subtitles));
  EXPECT_EQ(first.passed_round, second.passed_round);
}

// Answers that fail every round (here an unknown region, each time) give way to the offline
// reasoner with a warning, and are not served from the cache on the next run.
TEST(LlmBackend, AnswersFailingEveryRoundFallBackOfflineAndAreNotCached) {
  ScriptedServer server([](const std::string& step, int) -> std::string {
    if (step == "Lyrics2Emo") return kEmotions;
    if (step == "Validation") return kJudgePass;
    return R"({"subtitles": [{"line": 1, "region": "tongue", "start": 0.5, "end": 2.0, "description": "wiggle"}]})";
  });
  const auto config = config_for(server, "useless");
  LlmClient* client = nullptr;
  auto r = run_llm(server, config, &client);
  EXPECT_EQ(r.backend, "offline (fallback from llm)");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("no answer passed validation in 3 round(s)"), std::string::npos) << r.warnings[0];
  EXPECT_GT(r.passed_round, 0);
  EXPECT_FALSE(r.subtitles.empty());
  EXPECT_EQ(r.trace["backend"], "offline (fallback from llm)");
  EXPECT_EQ(r.trace["failed_backend_trace"]["rounds"].size(), 3u);
  // (A round whose prompt repeats an earlier round's is answered from the cache within a run.)
  const std::size_t sent = server.count();
  const int hits_within_run = client->cache_hits();
  auto again = run_llm(server, config, &client);
  EXPECT_EQ(client->cache_hits(), hits_within_run);
  EXPECT_EQ(server.count(), 2 * sent) << "the failed answers were replayed from the cache";
  EXPECT_EQ(again.backend, "offline (fallback from llm)");
}

// A raw TCP server that answers the status line at once, then one header byte every 50 ms,
// forever: no single read ever waits long enough to time out.
class HeaderTrickleServer {
 public:
  HeaderTrickleServer() {
    listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof addr;
    if (listener_ < 0 || ::bind(listener_, reinterpret_cast<sockaddr*>(&addr), len) != 0 || ::listen(listener_, 4) != 0 ||
        ::getsockname(listener_, reinterpret_cast<sockaddr*>(&addr), &len) != 0)
      throw std::runtime_error("cannot listen on 127.0.0.1");
    port_ = ntohs(addr.sin_port);
    thread_ = std::thread([this] {
      const int conn = ::accept(listener_, nullptr, nullptr);
      if (conn < 0) return;
      const std::string status = "HTTP/1.1 200 OK\r\n";
      bool open = ::send(conn, status.data(), status.size(), MSG_NOSIGNAL) > 0;
      const std::string header = "X-Slow: a\r\n";
      for (std::size_t i = 0; open && !stopping_; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        open = ::send(conn, &header[i % header.size()], 1, MSG_NOSIGNAL) > 0;
      }
      ::close(conn);
    });
  }
  ~HeaderTrickleServer() {
    stopping_ = true;
    ::shutdown(listener_, SHUT_RDWR);  // wakes an accept that never got a connection
    thread_.join();
    ::close(listener_);
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

 private:
  int listener_ = -1;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

TEST(LlmBackend, HeadersTrickledForeverStopAtTheOverallDeadline) {
  HeaderTrickleServer server;
  LlmConfig c;
  c.url = server.url();
  c.model = "m";
  c.request_timeout_s = 30.0;  // never trips: a byte arrives every 50 ms
  c.deadline_s = 1.0;
  c.max_retries = 0;
  LlmClient client(c);
  const auto start = std::chrono::steady_clock::now();
  try {
    client.chat({{"user", "hello"}});
    FAIL() << "a never-ending answer was accepted";
  } catch (const BackendUnavailable& e) {
    EXPECT_NE(std::string(e.what()).find("overall deadline of 1 s passed"), std::string::npos) << e.what();
  }
  // Unbounded before the watchdog; the request's own timeout (30 s) is far off.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

TEST(LlmBackend, BadUrlIsAUserError) {
  LlmConfig c;
  c.url = "ftp://example.org";
  EXPECT_THROW(LlmClient{c}, UserError);
}

}  // namespace
}  // namespace t2s
#endif
