// What keeps a web page the user happens to visit from driving a service on loopback (the
// Jupyter rules): a Host header that is not this server's name is refused (DNS rebinding
// hands a page our address under its own name); a mutating request from another origin is
// refused; and a mutating request must say Content-Type: application/json, which a page can
// only send after a CORS preflight that this server never grants. Used by Api::dispatch and
// by the static files; no sockets.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "api/http_message.hpp"

namespace porodem::api {

struct SiteGuard {
  // The address the server listens on ("127.0.0.1", "0.0.0.0", "::1", ...); empty: loopback.
  std::string bound_host;
  // --allowed-host: further names this server answers to; "*" turns the Host check off.
  std::vector<std::string> allowed_hosts;

  // The refusal (403 host_not_allowed, 403 cross_origin, 415 unsupported_media_type) or none.
  std::optional<Response> check(const Request& request) const;
};

// "Example.org:8080" -> "example.org", "[::1]:8080" -> "::1".
std::string host_of_authority(std::string_view authority);
// An IP literal of this machine's loopback interface ("127.0.0.1", "127.1.2.3", "::1"); not
// a name ("localhost" is resolved by the caller that accepts it).
bool is_loopback_address(std::string_view host);
bool host_allowed(std::string_view host, const SiteGuard& guard);
bool is_mutating(const Request& request);

}  // namespace porodem::api
