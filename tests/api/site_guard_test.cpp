// The site rules (api/site_guard.hpp) through dispatch: what a web page could send to a
// loopback service (Content-Type, Origin, Host), and the host and loopback parsing.
#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"
#include "api/site_guard.hpp"

namespace porodem::api {
namespace {

TEST_F(Dispatch, MutatingRequestsNeedJsonContentType) {
  const std::string body = kTiny.dump();
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", body, {{"Content-Type", "text/plain"}})),
            "415 unsupported_media_type");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", body,
                         {{"Content-Type", "application/x-www-form-urlencoded"}})),
            "415 unsupported_media_type");
  EXPECT_EQ(refusal(call("POST", "/api/v1/studies", body, {{"Content-Type", "multipart/form-data"}})),
            "415 unsupported_media_type");
  EXPECT_EQ(service_->store().count_jobs(JobFilter{}), 0) << "a refused POST created a job";
  EXPECT_EQ(call("POST", "/api/v1/jobs", body, {{"Content-Type", "Application/JSON; charset=utf-8"}}).status, 201);
  // A DELETE carries no body and needs no type.
  EXPECT_NE(call("DELETE", "/api/v1/jobs/1").status, 415);
}

TEST_F(Dispatch, CrossSiteOriginOnAMutatingRequestIsRefused) {
  Headers evil = {{"Host", "127.0.0.1:8080"}, {"Origin", "http://evil.example"}};
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", kTiny.dump(), evil)), "403 cross_origin");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/jobs/1", "", evil)), "403 cross_origin");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", kTiny.dump(),
                         {{"Host", "127.0.0.1:8080"}, {"Origin", "null"}})),
            "403 cross_origin");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", kTiny.dump(),
                         {{"Host", "127.0.0.1:8080"}, {"Sec-Fetch-Site", "cross-site"}})),
            "403 cross_origin");
  EXPECT_EQ(service_->store().count_jobs(JobFilter{}), 0);
  // Reading is not a mutation: the page cannot read the answer without CORS anyway.
  EXPECT_EQ(call("GET", "/api/v1/jobs", "", evil).status, 200);
  // The front end served by this server: same origin.
  EXPECT_EQ(call("POST", "/api/v1/jobs", kTiny.dump(),
                 {{"Host", "127.0.0.1:8080"}, {"Origin", "http://127.0.0.1:8080"}}).status, 201);
}

TEST_F(Dispatch, HostOutsideTheServersNamesIsRefused) {
  // DNS rebinding: the page's own name, resolved to 127.0.0.1.
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs", "", {{"Host", "evil.example:8080"}})), "403 host_not_allowed");
  EXPECT_EQ(refusal(call("GET", "/healthz", "", {{"Host", "192.168.1.7"}})), "403 host_not_allowed");
  for (const char* ok : {"127.0.0.1:8080", "localhost:8080", "LOCALHOST", "app.localhost:1", "[::1]:8080",
                         "127.0.0.2"})
    EXPECT_EQ(call("GET", "/healthz", "", {{"Host", ok}}).status, 200) << ok;

  ApiOptions options;
  options.site.bound_host = "10.0.0.5";
  options.site.allowed_hosts = {"lab-server.example"};
  open(options);
  EXPECT_EQ(call("GET", "/healthz", "", {{"Host", "10.0.0.5:8080"}}).status, 200);
  EXPECT_EQ(call("GET", "/healthz", "", {{"Host", "Lab-Server.example:8080"}}).status, 200);
  EXPECT_EQ(refusal(call("GET", "/healthz", "", {{"Host", "10.0.0.6:8080"}})), "403 host_not_allowed");
  EXPECT_EQ(refusal(call("GET", "/healthz", "", {{"Host", "other.example"}})), "403 host_not_allowed");

  options.site.bound_host = "0.0.0.0";
  options.site.allowed_hosts.clear();
  open(options);
  EXPECT_EQ(call("GET", "/healthz", "", {{"Host", "10.0.0.6:8080"}}).status, 200) << "an IP literal";
  EXPECT_EQ(refusal(call("GET", "/healthz", "", {{"Host", "rebind.example"}})), "403 host_not_allowed");
  options.site.allowed_hosts = {"*"};
  open(options);
  EXPECT_EQ(call("GET", "/healthz", "", {{"Host", "rebind.example"}}).status, 200);
}

TEST(HostOfAuthority, PortsBracketsCaseAndTrailingDot) {
  EXPECT_EQ(host_of_authority("Example.ORG:8080"), "example.org");
  EXPECT_EQ(host_of_authority("[::1]:8080"), "::1");
  EXPECT_EQ(host_of_authority("localhost."), "localhost");
  EXPECT_EQ(host_of_authority("127.0.0.1"), "127.0.0.1");
}

// The rule `serve` applies before it listens without a token, and the Host check applies.
TEST(LoopbackAddress, OnlyIpLiteralsOfTheLoopbackInterface) {
  for (const char* yes : {"127.0.0.1", "127.1.2.3", "::1", "0:0:0:0:0:0:0:1"})
    EXPECT_TRUE(is_loopback_address(yes)) << yes;
  for (const char* no : {"0.0.0.0", "::", "10.0.0.1", "128.0.0.1", "127.example.org", "localhost", ""})
    EXPECT_FALSE(is_loopback_address(no)) << no;
}

}  // namespace
}  // namespace porodem::api
