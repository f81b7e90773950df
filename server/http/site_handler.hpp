// The whole site behind one handler: what the transport calls with every request. The
// API's paths (/api/..., /healthz, /metrics) go to the API's handler (api::Api::dispatch);
// everything else, and the API reference page /api/docs, is a file of the web folder,
// under the site's Host rules. The answer is a response with a body, a file to stream, or
// an event stream (api::Response::events); a handler that throws answers 500.
#pragma once

#include <string>
#include <string_view>

#include "api/http_message.hpp"
#include "api/site_guard.hpp"
#include "http/http_server.hpp"

namespace porodem::server {

struct SiteOptions {
  std::string web_dir;  // static files; empty: none
  api::SiteGuard site;  // Host rules for the static files (the API applies its own)
};

class SiteHandler {
 public:
  SiteHandler(Handler api, SiteOptions options);

  api::Response operator()(const api::Request& request) const;

  // The paths the API answers, and the API reference page among them, which is a file.
  static bool is_api_path(std::string_view target);
  static bool is_api_docs_path(std::string_view target);

 private:
  api::Response static_file(const api::Request& request, bool docs) const;

  Handler api_;
  SiteOptions options_;
};

}  // namespace porodem::server
