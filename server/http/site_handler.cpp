#include "http/site_handler.hpp"

#include <exception>
#include <utility>

#include "http/static_files.hpp"

namespace porodem::server {

SiteHandler::SiteHandler(Handler api, SiteOptions options)
    : api_(std::move(api)), options_(std::move(options)) {}

// The API reference page (web/api-docs.html, Redoc over /api/v1/openapi.json): a static
// file under the API's prefix.
bool SiteHandler::is_api_docs_path(std::string_view target) {
  const auto path = target.substr(0, target.find('?'));
  return path == "/api/docs" || path == "/api/docs/";
}

bool SiteHandler::is_api_path(std::string_view target) {
  const auto path = target.substr(0, target.find('?'));
  return path.rfind("/api/", 0) == 0 || path == "/api" || path == "/healthz" || path == "/metrics";
}

api::Response SiteHandler::operator()(const api::Request& request) const {
  try {
    const bool docs = is_api_docs_path(request.target);
    if (!docs && is_api_path(request.target)) return api_(request);
    return static_file(request, docs);
  } catch (const std::exception& e) {
    return api::internal_error(request.method + " " + request.target + ": " + e.what());
  }
}

api::Response SiteHandler::static_file(const api::Request& request, bool docs) const {
  if (auto refused = options_.site.check(request)) return std::move(*refused);
  if (request.method != "GET" && request.method != "HEAD") {
    auto r = api::error_response(405, "method_not_allowed", "static files answer GET and HEAD only");
    r.headers["Allow"] = "GET, HEAD";
    return r;
  }
  const StaticLookup found = find_static_file(options_.web_dir, docs ? "/api-docs.html" : request.target);
  if (found.status == 403) return api::error_response(403, "forbidden", "path refused");
  if (found.status != 200) return api::error_response(404, "not_found", "no file " + request.target);
  api::Response r;
  r.file_path = found.file;
  r.content_type = found.content_type;
  return r;
}

}  // namespace porodem::server
