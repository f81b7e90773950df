// The transport-free shape of an HTTP exchange: what the server hands to dispatch() and
// what it writes back. Header names are matched case-insensitively.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace porodem::api {

class EventStream;

struct CaseInsensitiveLess {
  bool operator()(std::string_view a, std::string_view b) const;
};
using Headers = std::map<std::string, std::string, CaseInsensitiveLess>;

struct Request {
  std::string method = "GET";
  std::string target = "/";   // path and query, as on the request line
  Headers headers;
  std::string body;
  std::string header(std::string_view name) const;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  Headers headers;
  std::string body;
  // When set, the body is this file, streamed by the server (large downloads).
  std::string file_path;
  // When set, the response is a Server-Sent Events stream that stays open.
  std::shared_ptr<EventStream> events;

  static Response json(int status, const nlohmann::json& body);
  static Response text(int status, std::string body, std::string content_type);
  // The body parsed as JSON (tests, the CLI); null when it is not JSON.
  nlohmann::json json_body() const;
};

// The body of every refusal of the service, {"error": {"code", "message", "field"}}
// (docs/API.md): `field` names the input at fault, null when empty.
nlohmann::json error_body(const std::string& code, const std::string& message,
                          const std::string& field = "");
// A response with that body.
Response error_response(int status, const std::string& code, const std::string& message,
                        const std::string& field = "");

// A 500 that tells the client nothing of the internals: `detail` goes to the log (stderr)
// under a fresh request id, and the client gets that id (body and X-Request-Id) to quote.
Response internal_error(const std::string& detail);

// "/a/b?x=1&y=%20" -> path "/a/b" (percent-decoded per segment by split_path), query map.
struct Target {
  std::string path;
  std::map<std::string, std::string> query;
};
Target parse_target(std::string_view target);
// "/api/v1/jobs/7" -> {"api", "v1", "jobs", "7"}, each segment percent-decoded.
std::vector<std::string> split_path(std::string_view path);
// %XX and, when `plus_is_space`, '+' decoded; nullopt for a malformed escape.
std::optional<std::string> percent_decode(std::string_view s, bool plus_is_space);

}  // namespace porodem::api
