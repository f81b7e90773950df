#include "http/http_server.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <optional>
#include <stdexcept>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "api/event_stream.hpp"

namespace porodem::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

template <class Message>
void set_common_headers(Message& m, const api::Response& r) {
  m.set(http::field::server, "porodem");
  m.set(http::field::content_type, r.content_type);
  m.set("X-Content-Type-Options", "nosniff");
  for (const auto& [k, v] : r.headers) m.set(k, v);
}

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket&& socket, HttpServer& server) : stream_(std::move(socket)), server_(server) {
    ++server_.connection_count();
  }
  ~Session() {
    if (events_) events_->subscription().set_notify(nullptr);
    --server_.connection_count();
  }

  void run() {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&Session::do_read, shared_from_this()));
  }

 private:
  void do_read() {
    parser_.emplace();
    parser_->body_limit(server_.options().max_body_bytes);
    parser_->header_limit(16 * 1024);
    stream_.expires_after(std::chrono::seconds(server_.options().request_timeout_s));
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&Session::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
        ec == net::error::operation_aborted)
      return do_close();
    if (ec == http::error::body_limit) {
      keep_alive_ = false;
      version_ = parser_->get().version();
      return do_answer(api::error_response(413, "body_too_large",
                                           "the body is larger than " +
                                               std::to_string(server_.options().max_body_bytes) + " bytes"));
    }
    if (ec && ec.category() == http::make_error_code(http::error::bad_target).category()) {
      keep_alive_ = false;
      return do_answer(api::error_response(400, "bad_request", "malformed HTTP request: " + ec.message()));
    }
    if (ec) return do_close();

    auto req = parser_->release();
    version_ = req.version();
    keep_alive_ = req.keep_alive();
    head_ = req.method() == http::verb::head;
    api::Request request;
    request.method = std::string(req.method_string());
    request.target = std::string(req.target());
    for (const auto& f : req) request.headers[std::string(f.name_string())] = std::string(f.value());
    request.body = std::move(req.body());

    do_handle(std::move(request));
  }

  // The answer is computed off the I/O threads (the handler may be slow) and posted back
  // to this session's strand.
  void do_handle(api::Request request) {
    net::post(server_.handlers(), [self = shared_from_this(), request = std::move(request)] {
      api::Response r = self->server_.handle(request);
      net::post(self->stream_.get_executor(),
                [self, r = std::move(r)]() mutable { self->on_handle(std::move(r)); });
    });
  }

  void on_handle(api::Response r) { do_answer(std::move(r)); }

  // A buffered body, a streamed file, or (not for HEAD) an event stream.
  void do_answer(api::Response r) {
    if (r.events && !head_) return do_events_header(std::move(r));
    if (!r.file_path.empty()) {
      beast::error_code ec;
      http::file_body::value_type file;
      file.open(r.file_path.c_str(), beast::file_mode::scan, ec);
      if (ec) {
        r = api::error_response(404, "not_found", "the file is gone");
      } else if (head_) {
        auto res = std::make_shared<http::response<http::empty_body>>(
            static_cast<http::status>(r.status), version_);
        set_common_headers(*res, r);
        res->content_length(file.size());
        return do_write(res);
      } else {
        auto res = std::make_shared<http::response<http::file_body>>(
            std::piecewise_construct, std::make_tuple(std::move(file)),
            std::make_tuple(static_cast<http::status>(r.status), version_));
        set_common_headers(*res, r);
        res->prepare_payload();
        res->keep_alive(keep_alive_);
        return do_write(res);
      }
    }
    if (head_) {
      auto res = std::make_shared<http::response<http::empty_body>>(
          static_cast<http::status>(r.status), version_);
      set_common_headers(*res, r);
      res->content_length(r.body.size());
      res->keep_alive(keep_alive_);
      return do_write(res);
    }
    auto res = std::make_shared<http::response<http::string_body>>(
        static_cast<http::status>(r.status), version_);
    set_common_headers(*res, r);
    res->body() = std::move(r.body);
    res->prepare_payload();
    res->keep_alive(keep_alive_);
    do_write(res);
  }

  template <class Body>
  void do_write(std::shared_ptr<http::response<Body>> res) {
    const bool close = !keep_alive_ || res->need_eof();
    if (close) res->keep_alive(false);
    message_ = res;
    stream_.expires_after(std::chrono::seconds(server_.options().request_timeout_s));
    http::async_write(stream_, *res,
                      beast::bind_front_handler(&Session::on_write, shared_from_this(), close));
  }

  void on_write(bool close, beast::error_code ec, std::size_t) {
    message_.reset();
    if (ec) return do_close();
    if (close) return do_drain();
    do_read();
  }

  // After a refusal that ends the connection: stop sending, read what the client still
  // sends (briefly), so that it sees the answer instead of a reset.
  void do_drain() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.expires_after(std::chrono::seconds(1));
    stream_.async_read_some(net::buffer(discard_),
                            beast::bind_front_handler(&Session::on_drain, shared_from_this()));
  }

  void on_drain(beast::error_code ec, std::size_t n) {
    drained_ += n;
    if (ec || drained_ > 4 * server_.options().max_body_bytes) return do_close();
    stream_.async_read_some(net::buffer(discard_),
                            beast::bind_front_handler(&Session::on_drain, shared_from_this()));
  }

  // Server-Sent Events: a chunked response that stays open; each chunk is one or more
  // events, or a keep-alive comment when nothing happened for a while.
  void do_events_header(api::Response r) {
    events_ = r.events;
    keep_alive_ = false;
    sse_header_ = std::make_shared<http::response<http::empty_body>>(http::status::ok, version_);
    set_common_headers(*sse_header_, r);
    sse_header_->set("X-Accel-Buffering", "no");
    sse_header_->chunked(true);
    sse_header_->keep_alive(false);
    sse_serializer_ = std::make_shared<http::response_serializer<http::empty_body>>(*sse_header_);
    stream_.expires_after(std::chrono::seconds(server_.options().request_timeout_s));
    http::async_write_header(stream_, *sse_serializer_,
                             beast::bind_front_handler(&Session::on_events_header, shared_from_this()));
  }

  void on_events_header(beast::error_code ec, std::size_t) {
    if (ec) return do_close();
    std::weak_ptr<Session> weak = shared_from_this();
    auto gate = server_.gate();
    auto executor = stream_.get_executor();
    events_->subscription().set_notify([weak, gate, executor] {
      std::lock_guard lock(gate->mutex);
      if (!gate->open) return;
      net::post(executor, [weak] {
        if (auto self = weak.lock()) self->do_events_write();
      });
    });
    keep_alive_timer_.emplace(stream_.get_executor());
    do_events_wait();
    // A read that ends when the client goes away; anything it sends is ignored.
    stream_.expires_never();
    stream_.async_read_some(net::buffer(discard_),
                            beast::bind_front_handler(&Session::on_events_read, shared_from_this()));
    do_events_write();
  }

  void do_events_write(std::string text = {}) {
    if (closed_ || writing_) return;
    if (text.empty()) text = events_->take();
    if (text.empty()) return;
    out_ = std::move(text);
    writing_ = true;
    stream_.expires_after(std::chrono::seconds(server_.options().request_timeout_s));
    net::async_write(stream_, http::make_chunk(net::buffer(out_)),
                     beast::bind_front_handler(&Session::on_events_write, shared_from_this()));
  }

  void on_events_write(beast::error_code ec, std::size_t) {
    writing_ = false;
    if (ec) return do_close();
    do_events_write();
  }

  void do_events_wait() {
    keep_alive_timer_->expires_after(std::chrono::seconds(server_.options().keep_alive_s));
    keep_alive_timer_->async_wait(
        beast::bind_front_handler(&Session::on_events_wait, shared_from_this()));
  }

  void on_events_wait(beast::error_code ec) {
    if (ec || closed_) return;
    if (!writing_) do_events_write(api::EventStream::kKeepAlive);
    do_events_wait();
  }

  void on_events_read(beast::error_code ec, std::size_t) {
    if (ec) return do_close();
    stream_.async_read_some(net::buffer(discard_),
                            beast::bind_front_handler(&Session::on_events_read, shared_from_this()));
  }

  void do_close() {
    if (closed_) return;
    closed_ = true;
    if (events_) events_->subscription().set_notify(nullptr);
    if (keep_alive_timer_) keep_alive_timer_->cancel();
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.close();
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  HttpServer& server_;
  unsigned version_ = 11;
  bool keep_alive_ = true;
  bool head_ = false;
  bool closed_ = false;
  std::shared_ptr<void> message_;  // the answer being written
  std::size_t drained_ = 0;
  std::array<char, 4096> discard_{};
  // Event stream state.
  std::shared_ptr<api::EventStream> events_;
  std::shared_ptr<http::response<http::empty_body>> sse_header_;
  std::shared_ptr<http::response_serializer<http::empty_body>> sse_serializer_;
  std::optional<net::steady_timer> keep_alive_timer_;
  std::string out_;
  bool writing_ = false;
};

}  // namespace

HttpServer::HttpServer(ServerOptions options, Handler handler)
    : options_(std::move(options)),
      handler_(std::move(handler)),
      gate_(std::make_shared<NotifyGate>()),
      acceptor_(ioc_),
      handlers_(std::max<std::size_t>(1, options_.handler_threads)) {}

HttpServer::~HttpServer() { stop(); }

api::Response HttpServer::handle(const api::Request& request) const {
  try {
    return handler_(request);
  } catch (const std::exception& e) {
    return api::internal_error(request.method + " " + request.target + ": " + e.what());
  }
}

void HttpServer::start() {
  beast::error_code ec;
  const auto address = net::ip::make_address(options_.host, ec);
  if (ec) throw std::runtime_error("not an IP address: " + options_.host);
  const tcp::endpoint endpoint(address, options_.port);
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + options_.host + ":" +
                             std::to_string(options_.port) + ": " + ec.message());
  port_ = acceptor_.local_endpoint().port();
  running_ = true;
  do_accept();
  for (std::size_t i = 0; i < std::max<std::size_t>(1, options_.io_threads); ++i)
    io_threads_.emplace_back([this] { ioc_.run(); });
}

void HttpServer::do_accept() {
  acceptor_.async_accept(net::make_strand(ioc_),
                         beast::bind_front_handler(&HttpServer::on_accept, this));
}

void HttpServer::on_accept(beast::error_code ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
  if (!ec) {
    if (connections_ >= options_.max_connections) {
      socket.close(ec);
    } else {
      std::make_shared<Session>(std::move(socket), *this)->run();
    }
  }
  do_accept();
}

void HttpServer::stop() {
  if (!running_) return;
  running_ = false;
  net::post(acceptor_.get_executor(), [this] {
    beast::error_code ec;
    acceptor_.close(ec);
  });
  // Answers being computed finish and get written; then the I/O threads stop.
  handlers_.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  {
    std::lock_guard lock(gate_->mutex);
    gate_->open = false;
  }
  ioc_.stop();
  for (auto& t : io_threads_) t.join();
  io_threads_.clear();
}

}  // namespace porodem::server
