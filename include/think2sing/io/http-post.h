#pragma once
// One bounded HTTP POST for every client of a remote service (the LLM's chat completions, the
// transcription endpoint): an overall deadline that holds through connecting, the status line,
// the headers and the body (a watchdog shuts the socket when it passes, so a server trickling a
// byte now and then cannot stall a run), and a cap on the answer's size. Uses Debian's cpp-httplib
// (built with OpenSSL, so https works); a build without its pkg-config flags has no client and
// http_post throws NotImplementedError.
//
// Thread-safe (no shared state).
#include <chrono>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace t2s {

struct HttpPost {
  std::string base;          // "http://host:port"
  std::string path;          // "/v1/chat/completions"
  std::vector<std::pair<std::string, std::string>> headers;
  std::string content_type;  // of `body`
  std::string body;
};

struct HttpAnswer {
  enum class Outcome { kAnswered, kUnreachable, kDeadline, kTooLarge };
  Outcome outcome = Outcome::kUnreachable;
  int status = 0;            // kAnswered: the HTTP status
  std::string body;          // kAnswered: the whole answer (at most the cap)
  std::string problem;       // otherwise: what went wrong, a phrase ("connection refused", ...)
};

// True when this build has the HTTP client.
bool http_client_built();

// Splits "http://host:port/prefix/" into {"http://host:port", "/prefix"} (no trailing '/').
// Throws UserError naming `option` (e.g. "--llm-url") when `url` is not http:// or https://.
std::pair<std::string, std::string> split_http_url(const std::string& url, const std::string& option);

// POSTs `post` (taken by value: its body, which may be a whole song's WAV, moves into the request).
// Gives up when `deadline` passes (kDeadline), when the answer grows past
// `max_answer_bytes` (kTooLarge) or when one connect/read/write waits longer than `io_timeout_s`
// (kUnreachable); never throws for what the server does.
HttpAnswer http_post(HttpPost post, std::chrono::steady_clock::time_point deadline, double io_timeout_s,
                     std::size_t max_answer_bytes);

// A multipart/form-data body of `fields`; sets `content_type` (with the boundary) for it.
struct FormField {
  std::string name;
  std::string content;
  std::string filename;      // non-empty for a file part
  std::string content_type;  // of a file part
};
std::string multipart_form(const std::vector<FormField>& fields, std::string& content_type);

}  // namespace t2s
