// The HTTP/1.1 transport (Boost.Beast): accepts connections, reads requests, hands each to
// the handler on a thread pool (a slow route never holds up the I/O threads or the
// accept loop), and writes the answer back: a buffered body, a streamed file, or a
// Server-Sent Events stream that stays open. Sessions only move bytes; what to answer is
// the handler's business (the site: http/site_handler.hpp, the API and the web folder).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/thread_pool.hpp>

#include "api/http_message.hpp"

namespace porodem::server {

struct ServerOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;          // 0: any free port (see HttpServer::port())
  std::size_t io_threads = 2;
  std::size_t handler_threads = 4;
  std::size_t max_body_bytes = 1 << 20;
  std::size_t max_connections = 1024;  // beyond this, new connections are closed at once
  int request_timeout_s = 30;          // reading a request, writing an answer
  int keep_alive_s = 15;               // SSE comment lines at this interval
};

using Handler = std::function<api::Response(const api::Request&)>;

// Closed when the server stops: event notifications from worker threads stop posting
// into the I/O context from then on.
struct NotifyGate {
  std::mutex mutex;
  bool open = true;
};

class HttpServer {
 public:
  HttpServer(ServerOptions options, Handler handler);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds and starts the threads; throws std::runtime_error when the address is taken.
  void start();
  // Stops accepting, lets answers in progress finish (up to a second), closes the rest.
  void stop();
  unsigned short port() const { return port_; }
  std::size_t connections() const { return connections_; }

  // Used by sessions.
  const ServerOptions& options() const { return options_; }
  // The handler's answer; one that throws answers 500 (api::internal_error).
  api::Response handle(const api::Request& request) const;
  boost::asio::thread_pool& handlers() { return handlers_; }
  std::atomic<std::size_t>& connection_count() { return connections_; }
  const std::shared_ptr<struct NotifyGate>& gate() const { return gate_; }

 private:
  void do_accept();
  void on_accept(boost::system::error_code ec, boost::asio::ip::tcp::socket socket);

  ServerOptions options_;
  Handler handler_;
  std::atomic<std::size_t> connections_{0};  // before ioc_: sessions outlive the I/O threads
  std::shared_ptr<struct NotifyGate> gate_;
  boost::asio::io_context ioc_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::thread_pool handlers_;
  std::vector<std::thread> io_threads_;
  unsigned short port_ = 0;
  bool running_ = false;
};

}  // namespace porodem::server
