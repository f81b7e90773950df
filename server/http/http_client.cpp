#include "http/http_client.hpp"

#include <chrono>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace porodem::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

ServerUrl ServerUrl::parse(const std::string& url) {
  std::string rest = url;
  if (rest.rfind("https://", 0) == 0) throw std::invalid_argument("https is not supported: " + url);
  if (rest.rfind("http://", 0) == 0) rest = rest.substr(7);
  ServerUrl u;
  const auto slash = rest.find('/');
  std::string authority = rest.substr(0, slash);
  if (slash != std::string::npos) u.prefix = rest.substr(slash);
  while (!u.prefix.empty() && u.prefix.back() == '/') u.prefix.pop_back();
  std::string port;
  if (!authority.empty() && authority.front() == '[') {  // [IPv6]:port
    const auto close = authority.find(']');
    if (close == std::string::npos) throw std::invalid_argument("not a server URL: \"" + url + "\"");
    u.host = authority.substr(1, close - 1);
    if (close + 1 < authority.size() && authority[close + 1] == ':') port = authority.substr(close + 2);
  } else if (const auto colon = authority.rfind(':'); colon != std::string::npos) {
    u.host = authority.substr(0, colon);
    port = authority.substr(colon + 1);
  } else {
    u.host = authority;
  }
  u.port = port.empty() ? "80" : port;
  if (u.host.empty() || u.port.empty() || u.port.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("not a server URL: \"" + url + "\" (want http://HOST:PORT)");
  return u;
}

std::string ServerUrl::text() const { return "http://" + host + ":" + port + prefix; }

nlohmann::json ClientResponse::json() const {
  auto j = nlohmann::json::parse(body, nullptr, false);
  return j.is_discarded() ? nlohmann::json() : j;
}

HttpClient::HttpClient(ServerUrl url, std::string token, int timeout_s)
    : url_(std::move(url)), token_(std::move(token)), timeout_s_(timeout_s) {}

namespace {

struct Connection {
  net::io_context ioc;
  beast::tcp_stream stream{ioc};
  int timeout_s = 30;

  // Runs one asynchronous operation to its end; the stream's timer bounds it, so that a
  // server that stops answering yields beast::error::timeout instead of a hang.
  template <class Start>
  beast::error_code run(Start&& start) {
    beast::error_code result = net::error::would_block;
    stream.expires_after(std::chrono::seconds(timeout_s));
    start([&result](beast::error_code ec, auto&&...) { result = ec; });
    ioc.restart();
    ioc.run();
    return result;
  }
};

void connect(Connection& c, const ServerUrl& url, int timeout_s) {
  c.timeout_s = timeout_s;
  tcp::resolver resolver(c.ioc);
  beast::error_code ec;
  const auto results = resolver.resolve(url.host, url.port, ec);
  if (ec) throw std::runtime_error("cannot resolve " + url.host + ": " + ec.message());
  ec = c.run([&](auto handler) { c.stream.async_connect(results, handler); });
  if (ec) throw std::runtime_error("cannot reach the server at " + url.text() + ": " + ec.message());
}

http::request<http::string_body> make_request(const ServerUrl& url, const std::string& token,
                                              const std::string& method, const std::string& target,
                                              const std::string& body, const api::Headers& headers) {
  http::request<http::string_body> req;
  req.method_string(method);
  req.target(url.prefix + target);
  req.version(11);
  req.set(http::field::host, url.host + ":" + url.port);
  req.set(http::field::user_agent, "porodem-client");
  if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
  if (!body.empty()) req.set(http::field::content_type, "application/json");
  for (const auto& [k, v] : headers) req.set(k, v);
  req.body() = body;
  req.prepare_payload();
  req.keep_alive(false);
  return req;
}

// GET `target` on a new connection `c` and read the answer's header into `parser`, its body
// left to the caller to read as it comes (a file, an event stream): no size limit.
template <class Body>
void get_header(Connection& c, const ServerUrl& url, const std::string& token, int timeout_s,
                const std::string& target, const api::Headers& headers, beast::flat_buffer& buffer,
                http::response_parser<Body>& parser) {
  connect(c, url, timeout_s);
  auto req = make_request(url, token, "GET", target, {}, headers);
  beast::error_code ec = c.run([&](auto handler) { http::async_write(c.stream, req, handler); });
  if (ec) throw std::runtime_error("sending to " + url.text() + " failed: " + ec.message());
  parser.body_limit(std::numeric_limits<std::uint64_t>::max());  // boost::none misbehaves in 1.74
  ec = c.run([&](auto handler) { http::async_read_header(c.stream, buffer, parser, handler); });
  if (ec) throw std::runtime_error("reading the answer to " + target + " from " + url.text() + " failed: " + ec.message());
}

}  // namespace

ClientResponse HttpClient::request(const std::string& method, const std::string& target,
                                   const std::string& body, const api::Headers& headers) const {
  Connection c;
  connect(c, url_, timeout_s_);
  beast::error_code ec;
  auto req = make_request(url_, token_, method, target, body, headers);
  ec = c.run([&](auto handler) { http::async_write(c.stream, req, handler); });
  if (ec) throw std::runtime_error("sending to " + url_.text() + " failed: " + ec.message());
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(1ull << 31);
  if (method == "HEAD") parser.skip(true);  // the answer's Content-Length describes no body
  ec = c.run([&](auto handler) { http::async_read(c.stream, buffer, parser, handler); });
  if (ec) throw std::runtime_error("reading the answer to " + target + " from " + url_.text() + " failed: " + ec.message());
  const auto& res = parser.get();
  ClientResponse out;
  out.status = static_cast<int>(res.result_int());
  out.body = res.body();
  for (const auto& f : res) out.headers[std::string(f.name_string())] = std::string(f.value());
  out.content_type = std::string(res[http::field::content_type]);
  c.stream.socket().shutdown(tcp::socket::shutdown_both, ec);
  return out;
}

int HttpClient::download(const std::string& target, const std::string& file) const {
  Connection c;
  beast::flat_buffer buffer;
  http::response_parser<http::file_body> parser;
  get_header(c, url_, token_, timeout_s_, target, {}, buffer, parser);
  beast::error_code ec;
  const int status = static_cast<int>(parser.get().result_int());
  if (status != 200) return status;
  const std::string part = file + ".part";
  parser.get().body().open(part.c_str(), beast::file_mode::write, ec);
  if (ec) throw std::runtime_error("cannot write " + part + ": " + ec.message());
  ec = c.run([&](auto handler) { http::async_read(c.stream, buffer, parser, handler); });
  parser.get().body().close();
  if (ec) {
    std::filesystem::remove(part);
    throw std::runtime_error("download of " + target + " broke off: " + ec.message());
  }
  std::filesystem::rename(part, file);
  return status;
}

void HttpClient::follow_events(
    const std::string& target,
    const std::function<bool(const std::string&, const std::string&)>& on_event) const {
  Connection c;
  beast::flat_buffer buffer;
  http::response_parser<http::empty_body> parser;
  get_header(c, url_, token_, timeout_s_, target, {{"Accept", "text/event-stream"}}, buffer, parser);
  beast::error_code ec;
  if (parser.get().result_int() != 200)
    throw std::runtime_error("event stream " + target + " answered " +
                             std::to_string(parser.get().result_int()));
  std::string pending;
  bool stop = false;
  auto on_chunk = [&](std::uint64_t, beast::string_view body, beast::error_code& chunk_ec) {
    pending.append(body.data(), body.size());
    for (std::size_t end; !stop && (end = pending.find("\n\n")) != std::string::npos;) {
      const std::string block = pending.substr(0, end);
      pending.erase(0, end + 2);
      std::string type = "message", data;
      std::size_t pos = 0;
      bool any = false;
      while (pos <= block.size()) {
        const auto nl = block.find('\n', pos);
        const std::string line = block.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
        pos = nl == std::string::npos ? block.size() + 1 : nl + 1;
        if (line.rfind("event: ", 0) == 0) type = line.substr(7);
        else if (line.rfind("data: ", 0) == 0) {
          if (any) data.push_back('\n');
          data.append(line, 6, std::string::npos);
          any = true;
        }
      }
      if (any && !on_event(type, data)) stop = true;
    }
    if (stop) chunk_ec = net::error::operation_aborted;
    return body.size();
  };
  parser.on_chunk_body(on_chunk);
  while (!stop && !parser.is_done()) {
    // The server sends a comment at least every 15 s: a longer silence is a dead stream.
    ec = c.run([&](auto handler) { http::async_read_some(c.stream, buffer, parser, handler); });
    if (ec) break;
  }
  c.stream.socket().shutdown(tcp::socket::shutdown_both, ec);
}

}  // namespace porodem::server
