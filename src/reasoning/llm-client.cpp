#include "think2sing/reasoning/llm-client.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>
#include <utility>

#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/io/http-post.h"
#include "think2sing/io/sqlite-db.h"
#include "think2sing/io/text-file.h"
#include "think2sing/reasoning/sing-cot.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

std::string fnv1a_hex(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull, g = 0x84222325cbf29ce4ull;
  for (unsigned char c : s) {
    h = (h ^ c) * 1099511628211ull;
    g = (g ^ c) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
  }
  return fmt::format("{:016x}{:016x}", h, g);
}

std::pair<std::string, std::string> split_url(const std::string& url) {
  auto [base, path] = split_http_url(url, "--llm-url");
  const std::string suffix = "/chat/completions";
  if (path.size() < suffix.size() || path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0) path += suffix;
  return {base, path};
}

// Deepest nesting of [ and { outside strings. Parsing 10 MB of '[' would build 10 million nested
// values (~1 GB); no chat completion or Sing-CoT answer nests more than a few levels.
constexpr std::size_t kMaxJsonDepth = 256;
std::size_t json_depth(std::string_view s) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escape = false;
  for (const char c : s) {
    if (in_string) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}


// A chat completion of a few KB is normal; a reply larger than this is a broken server.
constexpr std::size_t kMaxAnswerBytes = 64u << 20;

}  // namespace

fs::path default_llm_cache_path() {
  if (const char* p = std::getenv("THINK2SING_LLM_CACHE"); p && *p) return p;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return fs::path(x) / "think2sing" / "llm-cache.sqlite";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "think2sing" / "llm-cache.sqlite";
  return fs::temp_directory_path() / "think2sing-llm-cache.sqlite";
}

std::optional<nlohmann::json> extract_json_object(std::string_view text) {
  auto parse = [](std::string_view s) -> std::optional<nlohmann::json> {
    if (json_depth(s) > kMaxJsonDepth) return std::nullopt;
    auto j = nlohmann::json::parse(s, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return std::nullopt;
    return j;
  };
  if (auto j = parse(text)) return j;
  // A fenced block: ```json ... ``` or ``` ... ```.
  if (auto open = text.find("```"); open != std::string_view::npos) {
    auto body = text.find('\n', open);
    auto close = body == std::string_view::npos ? body : text.find("```", body);
    if (close != std::string_view::npos)
      if (auto j = parse(text.substr(body + 1, close - body - 1))) return j;
  }
  // The first balanced {...} (braces inside strings skipped). Only the first kMaxOpenings '{' are
  // tried: each try scans to the end of an unbalanced answer, so trying every brace of a 10 MB
  // answer of braces would take hours.
  constexpr int kMaxOpenings = 64;
  int openings = 0;
  for (std::size_t start = text.find('{'); start != std::string_view::npos && openings++ < kMaxOpenings;
       start = text.find('{', start + 1)) {
    int depth = 0;
    bool in_string = false, escape = false;
    for (std::size_t i = start; i < text.size(); ++i) {
      const char c = text[i];
      if (in_string) {
        if (escape) escape = false;
        else if (c == '\\') escape = true;
        else if (c == '"') in_string = false;
        continue;
      }
      if (c == '"') in_string = true;
      else if (c == '{') ++depth;
      else if (c == '}' && --depth == 0) {
        if (auto j = parse(text.substr(start, i - start + 1))) return j;
        break;
      }
    }
  }
  return std::nullopt;
}

LlmClient::LlmClient(LlmConfig config) : config_(std::move(config)) {
  std::tie(base_, path_) = split_url(config_.url);
  if (!config_.cache.empty()) {
    if (config_.cache.has_parent_path()) fs::create_directories(config_.cache.parent_path());
    cache_ = std::make_unique<Database>(config_.cache, true);
    cache_->exec("CREATE TABLE IF NOT EXISTS llm_cache(key TEXT PRIMARY KEY, request TEXT, response TEXT, created TEXT)");
  }
}

LlmClient::~LlmClient() = default;

void LlmClient::forget_answers() {
  if (cache_) {
    for (const auto& key : answered_keys_) {
      auto del = cache_->prepare("DELETE FROM llm_cache WHERE key = ?");
      del.bind(1, std::string_view(key)).run();
    }
  }
  answered_keys_.clear();
}

std::string LlmClient::chat(const std::vector<ChatMessage>& messages) {
  nlohmann::json body = {{"model", config_.model}, {"temperature", config_.temperature}, {"messages", nlohmann::json::array()}};
  for (const auto& m : messages) body["messages"].push_back({{"role", m.role}, {"content", m.content}});
  // The cache key covers everything that decides the answer (json mode too); the URL does not.
  nlohmann::json keyed = body;
  keyed["json_mode"] = config_.json_mode;
  const std::string request = keyed.dump();
  const std::string key = fnv1a_hex(request);
  if (cache_) {
    auto st = cache_->prepare("SELECT request, response FROM llm_cache WHERE key = ?");
    st.bind(1, std::string_view(key));
    if (st.step() && st.column_text(0) == request) {
      ++cache_hits_;
      answered_keys_.push_back(key);
      return st.column_text(1);
    }
  }
  if (!http_client_built()) throw BackendUnavailable("this build of think2sing has no HTTP client (cpp-httplib without OpenSSL)");
  using clock = std::chrono::steady_clock;
  if (!first_) first_ = clock::now();
  const auto deadline = *first_ + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(config_.deadline_s));
  double backoff = config_.backoff_s;
  std::string last_problem;
  int tries = 0;
  for (int attempt = 0; attempt <= config_.max_retries; ++attempt) {
    if (clock::now() >= deadline) {
      last_problem += fmt::format("{}overall deadline of {:.0f} s passed", last_problem.empty() ? "" : "; ", config_.deadline_s);
      break;
    }
    nlohmann::json send = body;
    if (config_.json_mode) send["response_format"] = {{"type", "json_object"}};
    HttpPost post{base_, path_, {}, "application/json", send.dump()};
    if (!config_.api_key.empty()) post.headers.emplace_back("Authorization", "Bearer " + config_.api_key);
    ++requests_;
    ++tries;
    const HttpAnswer res = http_post(std::move(post), deadline, config_.request_timeout_s, kMaxAnswerBytes);
    bool retry = false;
    if (res.outcome == HttpAnswer::Outcome::kTooLarge) {
      throw BackendUnavailable(fmt::format("{}{}: {}", base_, path_, res.problem));
    } else if (res.outcome == HttpAnswer::Outcome::kDeadline) {
      last_problem = fmt::format("{}{}: overall deadline of {:.0f} s passed", base_, path_, config_.deadline_s);
      break;
    } else if (res.outcome != HttpAnswer::Outcome::kAnswered) {
      last_problem = fmt::format("cannot reach {}{}: {}", base_, path_, res.problem);
      retry = true;
    } else if (res.status == 400 && config_.json_mode && res.body.find("response_format") != std::string::npos) {
      log_warn("{} does not take response_format; asking without JSON mode", base_);
      config_.json_mode = false;
      --attempt;  // not a failure of the server
      continue;
    } else if (res.status == 429 || res.status >= 500) {
      last_problem = fmt::format("{}{} answered HTTP {}", base_, path_, res.status);
      retry = true;
    } else if (res.status != 200) {
      throw BackendUnavailable(fmt::format("{}{} answered HTTP {}: {}", base_, path_, res.status, utf8_excerpt(res.body, 300)));
    } else {
      auto j = json_depth(res.body) > kMaxJsonDepth ? nlohmann::json(nlohmann::json::value_t::discarded)
                                                    : nlohmann::json::parse(res.body, nullptr, false);
      if (j.is_discarded() || !j.contains("choices") || !j["choices"].is_array() || j["choices"].empty() ||
          !j["choices"][0].contains("message") || !j["choices"][0]["message"].contains("content") ||
          !j["choices"][0]["message"]["content"].is_string()) {
        throw BackendUnavailable(fmt::format("{}{}: the answer is not a chat completion: {}", base_, path_, utf8_excerpt(res.body, 200)));
      }
      std::string content = j["choices"][0]["message"]["content"].get<std::string>();
      if (cache_) {
        auto ins = cache_->prepare("INSERT OR REPLACE INTO llm_cache(key, request, response, created) VALUES (?, ?, ?, datetime('now'))");
        ins.bind(1, std::string_view(key)).bind(2, std::string_view(request)).bind(3, std::string_view(content)).run();
        answered_keys_.push_back(key);
      }
      return content;
    }
    if (retry && attempt < config_.max_retries) {
      const double wait = std::min(backoff, std::chrono::duration<double>(deadline - clock::now()).count());
      log_debug("LLM request failed ({}); retrying in {:.2f} s", last_problem, wait);
      if (wait > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      backoff *= 2.0;
    }
  }
  throw BackendUnavailable(fmt::format("LLM request failed after {} tries: {}", tries, last_problem));
}

}  // namespace t2s
