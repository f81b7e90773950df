#include "site_guard.hpp"

#include <algorithm>
#include <cctype>

#include <arpa/inet.h>

namespace porodem::api {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool is_ipv4(const std::string& h) {
  in_addr a{};
  return inet_pton(AF_INET, h.c_str(), &a) == 1;
}
bool is_ipv6(const std::string& h) {
  in6_addr a{};
  return inet_pton(AF_INET6, h.c_str(), &a) == 1;
}

}  // namespace

std::string host_of_authority(std::string_view authority) {
  authority = trim(authority);
  if (!authority.empty() && authority.front() == '[') {
    const auto close = authority.find(']');
    return lower(authority.substr(1, close == std::string_view::npos ? std::string_view::npos : close - 1));
  }
  // One colon: host:port. More: a bare IPv6 address (not valid in Host, but unambiguous).
  const auto colon = authority.find(':');
  if (colon != std::string_view::npos && authority.find(':', colon + 1) == std::string_view::npos)
    authority = authority.substr(0, colon);
  std::string h = lower(authority);
  if (!h.empty() && h.back() == '.') h.pop_back();  // "localhost." is localhost
  return h;
}

bool is_loopback_address(std::string_view host_view) {
  const std::string h(host_view);
  return (is_ipv4(h) && h.rfind("127.", 0) == 0) || (is_ipv6(h) && (h == "::1" || h == "0:0:0:0:0:0:0:1"));
}

bool host_allowed(std::string_view host_view, const SiteGuard& guard) {
  const std::string host(host_view);
  for (const auto& a : guard.allowed_hosts)
    if (a == "*" || host_of_authority(a) == host) return true;
  if (host == "localhost" || (host.size() > 10 && host.ends_with(".localhost"))) return true;
  if (is_loopback_address(host)) return true;
  const std::string bound = host_of_authority(guard.bound_host);
  if (!bound.empty() && host == bound) return true;
  // Bound to every address: any IP literal names this machine; DNS rebinding needs a name.
  if ((bound == "0.0.0.0" || bound == "::") && (is_ipv4(host) || is_ipv6(host))) return true;
  return false;
}

bool is_mutating(const Request& r) {
  return r.method == "POST" || r.method == "PUT" || r.method == "PATCH" || r.method == "DELETE";
}

std::optional<Response> SiteGuard::check(const Request& r) const {
  // HTTP/1.0 clients may leave Host out; a browser never does.
  const std::string host_header = r.header("Host");
  if (!host_header.empty() && !host_allowed(host_of_authority(host_header), *this))
    return error_response(403, "host_not_allowed",
                   "Host \"" + host_header +
                       "\" is not a name of this server (loopback addresses, localhost and the "
                       "listening address are; add others with --allowed-host)");
  if (!is_mutating(r)) return std::nullopt;

  const std::string origin = r.header("Origin");
  if (!origin.empty()) {
    const auto scheme_end = origin.find("://");
    const std::string authority = scheme_end == std::string::npos ? "" : origin.substr(scheme_end + 3);
    // Same origin: the page was served by this server under the name the request uses.
    const bool same = !authority.empty() && lower(authority) == lower(std::string(trim(host_header)));
    if (!same)
      return error_response(403, "cross_origin",
                     "a " + r.method + " from the page of another site (Origin " + origin +
                         ") is refused");
  } else if (lower(r.header("Sec-Fetch-Site")) == "cross-site") {
    return error_response(403, "cross_origin", "a " + r.method + " from the page of another site is refused");
  }

  if (r.method != "DELETE" || !r.body.empty()) {
    const std::string type = r.header("Content-Type");
    const std::string media = lower(trim(std::string_view(type).substr(0, type.find(';'))));
    if (media != "application/json")
      return error_response(415, "unsupported_media_type",
                     r.method + " needs Content-Type: application/json" +
                         (type.empty() ? std::string(" (none was sent)") : ", got \"" + type + "\""));
  }
  return std::nullopt;
}

}  // namespace porodem::api
