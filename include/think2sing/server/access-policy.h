#pragma once
// Who may talk to the studio. Loopback by default; any other address needs a token, checked on
// every request (API, events, files and the page alike). The token travels as
// `Authorization: Bearer TOKEN`, as the cookie `t2s_token` (set when the page is opened with
// `?token=TOKEN`, so that <audio>, EventSource and the model loader carry it), or as `?token=`.
// Without a token, requests must name a loopback host (Host header), so that a web page on
// another site cannot reach the studio through DNS rebinding. Requests that change something
// (anything but GET/HEAD) must not come from another site (Origin, Sec-Fetch-Site), so that a page
// elsewhere cannot post uploads or jobs to the studio through the user's browser.
//
// Thread-safety: const members are safe from any thread.
#include <string>
#include <string_view>

namespace t2s {

// 127.0.0.0/8, ::1 (with or without brackets) and "localhost".
bool is_loopback_host(std::string_view host);

// The parts of a request the policy reads.
struct AccessRequest {
  std::string host;           // Host header (may carry ":port")
  std::string authorization;  // Authorization header
  std::string cookie;         // Cookie header
  std::string query_token;    // ?token=
  std::string method = "GET";
  std::string origin;         // Origin header ("http://host:port"), empty when absent
  std::string fetch_site;     // Sec-Fetch-Site header: same-origin, same-site, cross-site, none
};

enum class AccessVerdict { kAllowed, kUnauthorized, kForeignHost, kCrossSite };

class AccessPolicy {
 public:
  static constexpr const char* kCookieName = "t2s_token";

  // Throws UserError when `bind_host` is not loopback and `token` is empty.
  AccessPolicy(const std::string& bind_host, std::string token);

  AccessVerdict check(const AccessRequest& request) const;
  bool token_required() const { return !token_.empty(); }
  // The Set-Cookie value that lets the page's later requests carry the token.
  std::string session_cookie() const;

 private:
  bool token_matches(std::string_view candidate) const;
  std::string token_;
};

}  // namespace t2s
