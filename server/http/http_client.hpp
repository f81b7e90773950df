// A small synchronous HTTP/1.1 client (Beast) for the `porodem` client commands and the
// end-to-end tests: one connection per request, plain http:// only.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/http_message.hpp"

namespace porodem::server {

struct ServerUrl {
  std::string host = "127.0.0.1";
  std::string port = "8080";
  std::string prefix;  // path before /api/v1, usually empty
  // "http://host:port[/prefix]" or "host:port". Throws std::invalid_argument.
  static ServerUrl parse(const std::string& url);
  std::string text() const;
};

struct ClientResponse {
  int status = 0;
  std::string content_type;
  std::string body;
  api::Headers headers;
  nlohmann::json json() const;  // null when the body is not JSON
};

class HttpClient {
 public:
  explicit HttpClient(ServerUrl url, std::string token = {}, int timeout_s = 30);

  // Throws std::runtime_error when the server cannot be reached.
  ClientResponse request(const std::string& method, const std::string& target,
                         const std::string& body = {}, const api::Headers& headers = {}) const;
  // Streams the body into `file` (written as file.part, renamed when complete). Returns the
  // status; the file is only written for 200.
  int download(const std::string& target, const std::string& file) const;
  // Follows a Server-Sent Events stream: `on_event(type, data)` for each event until it
  // returns false or the server closes. Comments (keep-alive) are skipped.
  void follow_events(const std::string& target,
                     const std::function<bool(const std::string& type, const std::string& data)>&
                         on_event) const;

  const ServerUrl& url() const { return url_; }

 private:
  ServerUrl url_;
  std::string token_;
  int timeout_s_;
};

}  // namespace porodem::server
