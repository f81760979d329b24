// Loopback by default; anything else needs a token, which every request must carry.
#include <gtest/gtest.h>

#include "think2sing/core/error.h"
#include "think2sing/server/access-policy.h"

namespace t2s {
namespace {

AccessRequest req(std::string host, std::string authorization = "", std::string cookie = "", std::string query_token = "") {
  AccessRequest r;
  r.host = std::move(host);
  r.authorization = std::move(authorization);
  r.cookie = std::move(cookie);
  r.query_token = std::move(query_token);
  return r;
}

TEST(AccessPolicy, LoopbackHosts) {
  for (const char* h : {"127.0.0.1", "127.0.0.1:8417", "127.1.2.3", "localhost", "localhost:80", "::1", "[::1]:8417", "[::1]"})
    EXPECT_TRUE(is_loopback_host(h)) << h;
  for (const char* h : {"0.0.0.0", "192.168.1.10", "evil.example", "localhost.evil.example", "128.0.0.1", "", "[::]:80", "::"})
    EXPECT_FALSE(is_loopback_host(h)) << h;
}

TEST(AccessPolicy, OtherAddressesNeedAToken) {
  EXPECT_THROW(AccessPolicy("0.0.0.0", ""), UserError);
  EXPECT_THROW(AccessPolicy("192.168.1.10", ""), UserError);
  EXPECT_NO_THROW(AccessPolicy("0.0.0.0", "s3cret-token"));
  EXPECT_NO_THROW(AccessPolicy("127.0.0.1", ""));
  EXPECT_THROW(AccessPolicy("0.0.0.0", "semi;colon"), UserError);
  EXPECT_THROW(AccessPolicy("0.0.0.0", "with space"), UserError);
}

TEST(AccessPolicy, WithoutATokenOnlyLoopbackHostHeadersPass) {
  AccessPolicy p("127.0.0.1", "");
  EXPECT_EQ(p.check(req("127.0.0.1:8417")), AccessVerdict::kAllowed);
  EXPECT_EQ(p.check(req("localhost:8417")), AccessVerdict::kAllowed);
  // DNS rebinding: a foreign name resolving to 127.0.0.1
  EXPECT_EQ(p.check(req("attacker.example:8417")), AccessVerdict::kForeignHost);
  EXPECT_EQ(p.check(req("")), AccessVerdict::kForeignHost);
}

TEST(AccessPolicy, TheTokenIsCheckedInEachPlaceItMayTravel) {
  AccessPolicy p("0.0.0.0", "s3cret-token");
  EXPECT_EQ(p.check(req("studio.lan", "Bearer s3cret-token")), AccessVerdict::kAllowed);
  EXPECT_EQ(p.check(req("studio.lan", "", "theme=dark; t2s_token=s3cret-token")), AccessVerdict::kAllowed);
  EXPECT_EQ(p.check(req("studio.lan", "", "", "s3cret-token")), AccessVerdict::kAllowed);
  for (const AccessRequest& bad : {req("studio.lan"), req("studio.lan", "Bearer s3cret-toke"),
                                   req("studio.lan", "Bearer s3cret-token2"), req("studio.lan", "s3cret-token"),
                                   req("studio.lan", "", "t2s_token=wrong"), req("studio.lan", "", "x_t2s_token=s3cret-token"),
                                   req("studio.lan", "", "", "S3CRET-TOKEN")})
    EXPECT_EQ(p.check(bad), AccessVerdict::kUnauthorized) << bad.authorization << bad.cookie << bad.query_token;
  EXPECT_NE(p.session_cookie().find("t2s_token=s3cret-token;"), std::string::npos);
  EXPECT_NE(p.session_cookie().find("HttpOnly"), std::string::npos);
}

TEST(AccessPolicy, ChangesMustComeFromTheStudiosOwnPage) {
  for (const char* token : {"", "s3cret-token"}) {
    AccessPolicy p("127.0.0.1", token);
    AccessRequest post = req("127.0.0.1:8417", std::string(*token ? "Bearer " : "") + token);
    post.method = "POST";
    EXPECT_EQ(p.check(post), AccessVerdict::kAllowed) << "no Origin: a script or curl";
    post.origin = "http://127.0.0.1:8417";
    post.fetch_site = "same-origin";
    EXPECT_EQ(p.check(post), AccessVerdict::kAllowed);
    post.origin = "https://evil.example";
    EXPECT_EQ(p.check(post), AccessVerdict::kCrossSite);
    post.origin = "http://127.0.0.1:8418";
    EXPECT_EQ(p.check(post), AccessVerdict::kCrossSite);
    post.origin = "null";
    EXPECT_EQ(p.check(post), AccessVerdict::kCrossSite);
    post.origin.clear();
    post.fetch_site = "cross-site";
    EXPECT_EQ(p.check(post), AccessVerdict::kCrossSite);
    // reading is not refused on these grounds (an <img> or <audio> elsewhere cannot read it anyway)
    AccessRequest get = post;
    get.method = "GET";
    EXPECT_EQ(p.check(get), AccessVerdict::kAllowed);
  }
}

}  // namespace
}  // namespace t2s
