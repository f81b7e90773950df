// The Beast transport over real loopback sockets, in process, with the fake solver: API
// answers, streamed downloads, Server-Sent Events, static files (content types, path
// traversal), refusals over the wire (huge bodies, malformed requests), and many
// concurrent clients with a consistent store afterwards.
#include "http/http_server.hpp"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>

#include "api/api.hpp"
#include "http/http_client.hpp"
#include "http/site_handler.hpp"
#include "jobs/results/result_file.hpp"
#include "jobs/service_fixture.hpp"

namespace porodem::server {
namespace {

using nlohmann::json;
using porodem::testing::wait_until;
namespace fs = std::filesystem;

const json kTiny = {{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0}};

class Loopback : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = porodem::testing::fresh_dir("http");
    web_ = dir_ + "/web";
    fs::create_directories(web_ + "/assets");
    std::ofstream(web_ + "/index.html") << "<!doctype html><title>PoroDEM</title>";
    std::ofstream(web_ + "/assets/app.js") << "export const x = 1;";
    std::ofstream(web_ + "/api-docs.html") << "<!doctype html><title>PoroDEM API reference</title>";
    std::ofstream(web_ + "/assets/style.css") << "body{}";
    std::ofstream(dir_ + "/secret.txt") << "outside the web folder";
    fs::create_symlink(dir_ + "/secret.txt", web_ + "/link.txt");

    service_ = porodem::testing::make_service(dir_ + "/data", 2);
    calibrations_ = std::make_unique<CalibrationService>(*service_);
    service_->start();
    calibrations_->start();
    api_ = std::make_unique<api::Api>(*service_, *calibrations_, api::ApiOptions{});
    ServerOptions options;
    options.host = "127.0.0.1";
    options.port = 0;
    options.keep_alive_s = 1;
    SiteOptions site;
    site.web_dir = web_;
    server_ = std::make_unique<HttpServer>(
        options, SiteHandler([this](const api::Request& r) { return api_->dispatch(r); }, site));
    server_->start();
    client_ = std::make_unique<HttpClient>(ServerUrl::parse("http://127.0.0.1:" + std::to_string(server_->port())));
  }
  void TearDown() override {
    server_->stop();
    calibrations_->stop();
    service_->stop();
  }

  // Sends raw bytes, returns what the server sends back until it closes or `seconds` pass.
  std::string raw(const std::string& bytes, double seconds = 10) {
    namespace net = boost::asio;
    net::io_context ioc;
    net::ip::tcp::socket s(ioc);
    s.connect({net::ip::make_address("127.0.0.1"), server_->port()});
    boost::system::error_code ec;
    net::write(s, net::buffer(bytes), ec);
    s.non_blocking(true);
    std::string out;
    char buf[4096];
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      const auto n = s.read_some(net::buffer(buf), ec);
      out.append(buf, n);
      if (ec == net::error::would_block || ec == net::error::try_again) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      } else if (ec) {
        break;
      }
    }
    return out;
  }

  std::string dir_, web_;
  std::unique_ptr<JobService> service_;
  std::unique_ptr<CalibrationService> calibrations_;
  std::unique_ptr<api::Api> api_;
  std::unique_ptr<HttpServer> server_;
  std::unique_ptr<HttpClient> client_;
};

TEST_F(Loopback, ApiDownloadAndEvents) {
  auto r = client_->request("POST", "/api/v1/jobs", kTiny.dump());
  ASSERT_EQ(r.status, 201);
  const auto id = r.json()["id"].get<std::int64_t>();
  EXPECT_EQ(r.content_type, "application/json");

  // Follow the job by SSE from its first state to the end.
  std::vector<std::string> seen;
  client_->follow_events("/api/v1/events?job=" + std::to_string(id),
                         [&](const std::string& type, const std::string& data) {
                           const auto e = json::parse(data);
                           EXPECT_EQ(e["id"], id);
                           seen.push_back(type + ":" + e["status"].get<std::string>());
                           return e["status"] != "succeeded";
                         });
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), "status:succeeded");

  const std::string file = dir_ + "/download.h5";
  EXPECT_EQ(client_->download("/api/v1/jobs/" + std::to_string(id) + "/result.h5", file), 200);
  const auto result = ResultFile::open(file);
  EXPECT_TRUE(result.complete());
  EXPECT_EQ(result.curve()["count"], 20);
  EXPECT_EQ(fs::file_size(file), fs::file_size(service_->job(id)->result_path));

  auto csv = client_->request("GET", "/api/v1/jobs/" + std::to_string(id) + "/curve?format=csv");
  EXPECT_EQ(csv.status, 200);
  EXPECT_EQ(csv.body, result.curve_csv());
  EXPECT_EQ(client_->request("HEAD", "/api/v1/jobs/" + std::to_string(id) + "/result.h5").headers["Content-Length"],
            std::to_string(fs::file_size(file)));
}

TEST_F(Loopback, EventStreamSendsKeepAlivesAndEndsWithTheClient) {
  // A stream with nothing to report still sends comment lines (every second here).
  const std::string refused = raw("GET /api/v1/events?study=1 HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(refused.rfind("HTTP/1.1 404", 0), 0u);  // no study 1 yet
  ASSERT_EQ(client_->request("POST", "/api/v1/studies", json({{"base", kTiny}, {"sweep", {{"seed", {1, 2}}}}}).dump()).status, 201);
  std::set<std::int64_t> done;
  client_->follow_events("/api/v1/events?study=1", [&](const std::string&, const std::string& data) {
    const auto e = json::parse(data);
    EXPECT_EQ(e["study_id"], 1);
    if (e["status"] == "succeeded") done.insert(e["id"].get<std::int64_t>());
    return done.size() < 2;
  });
  EXPECT_EQ(done.size(), 2u);
  const std::string idle = raw("GET /api/v1/events?study=1 HTTP/1.1\r\nHost: localhost\r\n\r\n", 2.5);
  EXPECT_EQ(idle.rfind("HTTP/1.1 200", 0), 0u);
  EXPECT_NE(idle.find("text/event-stream"), std::string::npos);
  EXPECT_NE(idle.find(": keep-alive"), std::string::npos);
  // Both clients have gone: their subscriptions end with them.
  EXPECT_TRUE(wait_until([&] { return service_->events().subscribers() == 0; }, 5));
}

TEST_F(Loopback, StaticFilesWithTypesAndNoWayOut) {
  auto index = client_->request("GET", "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  EXPECT_NE(index.body.find("PoroDEM"), std::string::npos);
  EXPECT_EQ(client_->request("GET", "/assets/app.js").content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(client_->request("GET", "/assets/style.css").content_type, "text/css; charset=utf-8");
  EXPECT_EQ(client_->request("GET", "/assets/").status, 404);
  EXPECT_EQ(client_->request("GET", "/missing.js").status, 404);
  EXPECT_EQ(client_->request("POST", "/index.html", "x").status, 405);
  // The API reference page: a static file under the API's prefix; the rest of it stays the API's.
  for (const char* path : {"/api/docs", "/api/docs/", "/api/docs?x=1"}) {
    const auto docs = client_->request("GET", path);
    EXPECT_EQ(docs.status, 200) << path;
    EXPECT_NE(docs.body.find("API reference"), std::string::npos) << path;
  }
  EXPECT_EQ(client_->request("GET", "/api/docs/x").json()["error"]["code"], "not_found");
  EXPECT_EQ(client_->request("GET", "/api-docs.html").status, 200);
  EXPECT_EQ(client_->request("POST", "/api/docs", "{}").status, 405);
  for (const char* path : {"/../secret.txt", "/assets/../../secret.txt", "/%2e%2e/secret.txt",
                           "/assets/%2e%2e/%2e%2e/secret.txt", "/..%2fsecret.txt", "/link.txt",
                           "/assets/..%5c..%5csecret.txt", "/%00index.html"}) {
    const auto r = client_->request("GET", path);
    EXPECT_GE(r.status, 400) << path;
    EXPECT_LT(r.status, 500) << path;
    EXPECT_EQ(r.body.find("outside the web folder"), std::string::npos) << path;
  }
  // The same over a raw request line, which no client library normalises.
  const std::string raw_answer = raw("GET /../secret.txt HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(raw_answer.find("outside the web folder"), std::string::npos);
  EXPECT_EQ(raw_answer.rfind("HTTP/1.1 4", 0), 0u) << raw_answer.substr(0, 40);
}

TEST_F(Loopback, RefusalsOverTheWireLeaveTheServerUp) {
  const auto kept = client_->request("POST", "/api/v1/jobs", kTiny.dump()).json()["id"].get<std::int64_t>();
  // A body over the limit: 413 as soon as the header says so.
  const std::string huge(3 << 20, 'x');
  auto big = client_->request("POST", "/api/v1/jobs", huge);
  EXPECT_EQ(big.status, 413);
  EXPECT_EQ(big.json()["error"]["code"], "body_too_large");
  const std::string chunked = raw("POST /api/v1/jobs HTTP/1.1\r\nHost: localhost\r\nContent-Length: 99999999\r\n\r\n{");
  EXPECT_EQ(chunked.rfind("HTTP/1.1 413", 0), 0u) << chunked.substr(0, 60);
  EXPECT_EQ(raw("NONSENSE\r\n\r\n").rfind("HTTP/1.1 400", 0), 0u);
  EXPECT_EQ(raw("GET / HTTP/1.1\r\nHost: localhost\r\nContent-Length: abc\r\n\r\n").rfind("HTTP/1.1 400", 0), 0u);
  EXPECT_EQ(client_->request("POST", "/api/v1/jobs", "{not json").status, 400);
  EXPECT_EQ(client_->request("POST", "/api/v1/jobs", json({{"saturation", "x"}}).dump()).status, 400);
  EXPECT_EQ(client_->request("POST", "/api/v1/jobs", json({{"saturation", 3}}).dump()).status, 400);
  EXPECT_EQ(client_->request("POST", "/api/v1/jobs", json({{"nope", 3}}).dump()).status, 400);
  EXPECT_EQ(client_->request("GET", "/api/v1/jobs/99999").status, 404);
  EXPECT_EQ(client_->request("GET", "/api/v1/jobs/-1").status, 404);
  // A client that connects and says nothing, or hangs up mid-request, harms no one.
  raw("POST /api/v1/jobs HTTP/1.1\r\nHost: localhost\r\nContent-Length: 100\r\n\r\n{\"a\"", 0.3);
  EXPECT_EQ(client_->request("GET", "/healthz").status, 200);
  auto list = client_->request("GET", "/api/v1/jobs");
  EXPECT_EQ(list.json()["total"], 1);
  EXPECT_EQ(list.json()["jobs"][0]["id"], kept);
}

TEST_F(Loopback, BrowserBorneRequestsAreRefusedOnTheWire) {
  const std::string host = "Host: 127.0.0.1:" + std::to_string(server_->port()) + "\r\n";
  const std::string body = kTiny.dump();
  auto post = [&](const std::string& headers) {
    return raw("POST /api/v1/jobs HTTP/1.1\r\n" + headers + "Content-Length: " +
               std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body);
  };
  // What a form or fetch() of any page may send without a CORS preflight.
  const auto plain = post(host + "Content-Type: text/plain\r\n");
  EXPECT_EQ(plain.rfind("HTTP/1.1 415", 0), 0u) << plain.substr(0, 200);
  EXPECT_NE(plain.find("unsupported_media_type"), std::string::npos);
  const auto none = post(host);
  EXPECT_EQ(none.rfind("HTTP/1.1 415", 0), 0u) << none.substr(0, 200);
  const auto cross = post(host + "Origin: http://evil.example\r\nContent-Type: application/json\r\n");
  EXPECT_EQ(cross.rfind("HTTP/1.1 403", 0), 0u) << cross.substr(0, 200);
  EXPECT_NE(cross.find("cross_origin"), std::string::npos);
  // DNS rebinding: the attacker's name for 127.0.0.1, on the API and on the static files.
  const auto rebound = raw("GET /api/v1/jobs HTTP/1.1\r\nHost: evil.example:" +
                           std::to_string(server_->port()) + "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(rebound.rfind("HTTP/1.1 403", 0), 0u) << rebound.substr(0, 200);
  EXPECT_NE(rebound.find("host_not_allowed"), std::string::npos);
  const auto page = raw("GET /index.html HTTP/1.1\r\nHost: evil.example\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(page.rfind("HTTP/1.1 403", 0), 0u) << page.substr(0, 200);
  EXPECT_EQ(service_->store().count_jobs(JobFilter{}), 0) << "a refused request created a job";
  // The same POST as the front end sends it is accepted.
  const auto ok = post(host + "Origin: http://127.0.0.1:" + std::to_string(server_->port()) +
                       "\r\nContent-Type: application/json\r\n");
  EXPECT_EQ(ok.rfind("HTTP/1.1 201", 0), 0u) << ok.substr(0, 200);
}

TEST_F(Loopback, ManyConcurrentClientsGetWellFormedAnswers) {
  const auto first = client_->request("POST", "/api/v1/jobs", kTiny.dump()).json()["id"].get<std::int64_t>();
  ASSERT_TRUE(wait_until([&] { return service_->job(first)->status == JobStatus::succeeded; }));
  constexpr int kClients = 24, kRequests = 20;
  std::atomic<int> created{0}, bad{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      HttpClient client(client_->url());
      for (int i = 0; i < kRequests; ++i) {
        try {
          ClientResponse r;
          switch ((c + i) % 5) {
            case 0:
              r = client.request("POST", "/api/v1/jobs", json({{"width_mm", 8}, {"height_mm", 8}, {"seed", 1000 + c * kRequests + i}}).dump());
              if (r.status == 201) ++created;
              else ++bad;
              break;
            case 1: r = client.request("GET", "/api/v1/jobs/" + std::to_string(first)); break;
            case 2: r = client.request("GET", "/api/v1/jobs/" + std::to_string(first) + "/curve"); break;
            case 3: r = client.request("GET", "/api/v1/jobs?limit=20"); break;
            default: r = client.request("GET", "/metrics"); break;
          }
          const bool json_ok = r.content_type.rfind("text/plain", 0) == 0 || !r.json().is_null();
          if (r.status != 200 && r.status != 201) ++bad;
          if (!json_ok) ++bad;
        } catch (const std::exception&) {
          ++bad;
        }
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(created, kClients * kRequests / 5);
  ASSERT_TRUE(wait_until([&] { return service_->store().status_counts().succeeded == created + 1; }, 60));
  const auto counts = service_->store().status_counts();
  EXPECT_EQ(counts.total(), created + 1);
  EXPECT_EQ(counts.failed + counts.queued + counts.running, 0);
  porodem::testing::expect_store_intact(dir_ + "/data/porodem.db");
}

TEST(ServerUrl, Parses) {
  EXPECT_EQ(ServerUrl::parse("http://10.0.0.2:9000").port, "9000");
  EXPECT_EQ(ServerUrl::parse("localhost:81/prefix/").prefix, "/prefix");
  EXPECT_EQ(ServerUrl::parse("http://[::1]:8080").host, "::1");
  EXPECT_EQ(ServerUrl::parse("http://example").port, "80");
  EXPECT_THROW(ServerUrl::parse("https://x:1"), std::invalid_argument);
  EXPECT_THROW(ServerUrl::parse("http://x:port"), std::invalid_argument);
}

}  // namespace
}  // namespace porodem::server
