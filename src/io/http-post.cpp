#include "think2sing/io/http-post.h"

#include <fmt/format.h>

// Debian's cpp-httplib is a compiled library built with OpenSSL, zlib and brotli: its header
// must see the same CPPHTTPLIB_* definitions (from `pkg-config cpp-httplib`) or the ABI differs.
#if defined(CPPHTTPLIB_OPENSSL_SUPPORT)
#define T2S_HAVE_HTTP_CLIENT 1
#include <httplib.h>
#endif

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

using Clock = std::chrono::steady_clock;

#if defined(T2S_HAVE_HTTP_CLIENT)
// Shuts the client's socket down when `deadline` passes before the request ends, and again every
// 50 ms until it does (a stop() that lands before the socket exists cancels nothing). The
// receiver bounds the body; this bounds the status line and headers too, which a server can
// trickle one byte at a time forever without tripping the per-read timeout.
class DeadlineWatchdog {
 public:
  DeadlineWatchdog(httplib::Client& client, Clock::time_point deadline)
      : thread_([this, &client, deadline]() mutable {
          std::unique_lock<std::mutex> lock(mutex_);
          while (!done_cv_.wait_until(lock, deadline, [this] { return done_; })) {
            client.stop();
            deadline = Clock::now() + std::chrono::milliseconds(50);
          }
        }) {}
  ~DeadlineWatchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    done_cv_.notify_one();
    thread_.join();
  }
  DeadlineWatchdog(const DeadlineWatchdog&) = delete;
  DeadlineWatchdog& operator=(const DeadlineWatchdog&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool done_ = false;
  std::thread thread_;  // last: it starts once the members it uses exist
};
#endif

}  // namespace

bool http_client_built() {
#if defined(T2S_HAVE_HTTP_CLIENT)
  return true;
#else
  return false;
#endif
}

std::pair<std::string, std::string> split_http_url(const std::string& url, const std::string& option) {
  const std::size_t scheme = url.rfind("http://", 0) == 0 ? 7 : url.rfind("https://", 0) == 0 ? 8 : 0;
  if (scheme == 0) throw UserError(fmt::format("{} '{}': expected an http:// or https:// URL", option, url));
  const auto slash = url.find('/', scheme);
  std::string base = slash == std::string::npos ? url : url.substr(0, slash);
  std::string path = slash == std::string::npos ? "" : url.substr(slash);
  while (!path.empty() && path.back() == '/') path.pop_back();
  return {base, path};
}

std::string multipart_form(const std::vector<FormField>& fields, std::string& content_type) {
  // A boundary that occurs in no part (a WAV could hold any bytes).
  std::string boundary = "think2sing-form-boundary";
  for (int salt = 0;; ++salt) {
    bool clash = false;
    for (const auto& f : fields) clash |= f.content.find(boundary) != std::string::npos;
    if (!clash) break;
    boundary = fmt::format("think2sing-form-boundary-{:08x}", static_cast<unsigned>(salt * 2654435761u));
  }
  std::string body;
  for (const auto& f : fields) {
    body += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + f.name + "\"";
    if (!f.filename.empty()) body += "; filename=\"" + f.filename + "\"";
    body += "\r\n";
    if (!f.content_type.empty()) body += "Content-Type: " + f.content_type + "\r\n";
    body += "\r\n" + f.content + "\r\n";
  }
  body += "--" + boundary + "--\r\n";
  content_type = "multipart/form-data; boundary=" + boundary;
  return body;
}

HttpAnswer http_post(HttpPost post, Clock::time_point deadline, double io_timeout_s, std::size_t max_answer_bytes) {
#if defined(T2S_HAVE_HTTP_CLIENT)
  HttpAnswer out;
  const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
  if (left <= 0.0) {
    out.outcome = HttpAnswer::Outcome::kDeadline;
    out.problem = "the deadline passed before the request";
    return out;
  }
  httplib::Client client(post.base);
  const double t = std::max(0.05, std::min(io_timeout_s, left));
  const auto sec = static_cast<time_t>(t);
  const auto usec = static_cast<time_t>((t - static_cast<double>(sec)) * 1e6);
  client.set_connection_timeout(sec, usec);
  client.set_read_timeout(sec, usec);
  client.set_write_timeout(sec, usec);
  httplib::Request req;
  req.method = "POST";
  req.path = post.path;
  for (const auto& [k, v] : post.headers) req.headers.emplace(k, v);
  req.headers.emplace("Content-Type", post.content_type);
  req.body = std::move(post.body);
  std::string answer;
  bool too_large = false;
  req.content_receiver = [&](const char* data, std::size_t n, std::uint64_t, std::uint64_t) {
    if (answer.size() + n > max_answer_bytes) return !(too_large = true);
    answer.append(data, n);
    return Clock::now() < deadline;
  };
  req.progress = [&](std::uint64_t, std::uint64_t) { return Clock::now() < deadline; };
  httplib::Result res = [&] {
    DeadlineWatchdog watchdog(client, deadline);
    return client.send(req);
  }();
  if (res) {
    out.outcome = HttpAnswer::Outcome::kAnswered;
    out.status = res->status;
    out.body = std::move(answer);
  } else if (too_large) {
    out.outcome = HttpAnswer::Outcome::kTooLarge;
    out.problem = fmt::format("the answer is larger than {} MiB", max_answer_bytes >> 20);
  } else if (Clock::now() >= deadline) {
    out.outcome = HttpAnswer::Outcome::kDeadline;
    out.problem = "the deadline passed before the answer was complete";
  } else {
    out.problem = fmt::format("{} (timeout {:.1f} s)", httplib::to_string(res.error()), t);
  }
  return out;
#else
  (void)post, (void)deadline, (void)io_timeout_s, (void)max_answer_bytes;
  throw NotImplementedError("an HTTP client (this build is not linked with cpp-httplib's pkg-config flags)");
#endif
}

}  // namespace t2s
