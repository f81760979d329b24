#include "think2sing/server/access-policy.h"

#include <arpa/inet.h>

#include <cctype>

#include "think2sing/core/error.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

// "host:port", "[v6]:port", "[v6]", "host" -> host.
std::string_view strip_port(std::string_view h) {
  if (!h.empty() && h.front() == '[') {
    const auto close = h.find(']');
    return close == std::string_view::npos ? h : h.substr(1, close - 1);
  }
  const auto colon = h.find(':');
  if (colon != std::string_view::npos && h.find(':', colon + 1) == std::string_view::npos) return h.substr(0, colon);
  return h;
}

// The value of cookie `name` in a Cookie header ("a=1; t2s_token=x").
std::string_view cookie_value(std::string_view header, std::string_view name) {
  std::size_t pos = 0;
  while (pos < header.size()) {
    std::size_t end = header.find(';', pos);
    if (end == std::string_view::npos) end = header.size();
    const std::string_view pair = trim(header.substr(pos, end - pos));
    const auto eq = pair.find('=');
    if (eq != std::string_view::npos && trim(pair.substr(0, eq)) == name) return trim(pair.substr(eq + 1));
    pos = end + 1;
  }
  return {};
}

}  // namespace

bool is_loopback_host(std::string_view host) {
  host = strip_port(host);
  if (host == "localhost") return true;
  const std::string h(host);
  in_addr v4{};
  if (inet_pton(AF_INET, h.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, h.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

AccessPolicy::AccessPolicy(const std::string& bind_host, std::string token) : token_(std::move(token)) {
  for (char c : token_) {
    // It is sent as a cookie value and in URLs: only characters that need no escaping there.
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.' && c != '_' && c != '~')
      throw UserError("--token: use letters, digits and - . _ ~ only");
  }
  if (!is_loopback_host(bind_host) && token_.empty())
    throw UserError("--host " + bind_host +
                    " is reachable from other machines: give an access token with --token (or THINK2SING_TOKEN)");
}

bool AccessPolicy::token_matches(std::string_view candidate) const {
  // Constant time in the candidate's content, so the token cannot be guessed byte by byte.
  unsigned diff = candidate.size() == token_.size() ? 0u : 1u;
  for (std::size_t i = 0; i < candidate.size(); ++i)
    diff |= static_cast<unsigned char>(candidate[i]) ^ static_cast<unsigned char>(token_[i % token_.size()]);
  return diff == 0;
}

AccessVerdict AccessPolicy::check(const AccessRequest& r) const {
  if (r.method != "GET" && r.method != "HEAD") {
    constexpr std::string_view kHttp = "http://";
    const std::string_view origin = r.origin;
    const bool same_origin =
        origin.empty() || (origin.substr(0, kHttp.size()) == kHttp && origin.substr(kHttp.size()) == r.host);
    if (!same_origin || r.fetch_site == "cross-site" || r.fetch_site == "same-site") return AccessVerdict::kCrossSite;
  }
  if (token_.empty()) return is_loopback_host(r.host) ? AccessVerdict::kAllowed : AccessVerdict::kForeignHost;
  constexpr std::string_view kBearer = "Bearer ";
  if (std::string_view(r.authorization).substr(0, kBearer.size()) == kBearer &&
      token_matches(trim(std::string_view(r.authorization).substr(kBearer.size()))))
    return AccessVerdict::kAllowed;
  if (const auto c = cookie_value(r.cookie, kCookieName); !c.empty() && token_matches(c)) return AccessVerdict::kAllowed;
  if (!r.query_token.empty() && token_matches(r.query_token)) return AccessVerdict::kAllowed;
  return AccessVerdict::kUnauthorized;
}

std::string AccessPolicy::session_cookie() const {
  return std::string(kCookieName) + "=" + token_ + "; Path=/; HttpOnly; SameSite=Strict";
}

}  // namespace t2s
