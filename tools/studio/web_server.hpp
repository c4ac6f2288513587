#pragma once
// One port that answers HTTP requests and keeps websockets open (websocketpp over standalone
// asio). This header shows no websocketpp or asio type: the library is compiled as C++17 in a
// target of its own (Debian's websocketpp 0.8.2 does not compile as C++20). Everything runs
// on the thread that calls run(), so requests are handled one at a time.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace olp::web {

struct HttpRequest {
  std::string method;    ///< "GET", "POST", ...
  std::string resource;  ///< the path with its query, "/api/state?token=..."
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  /// The value of header `name` (case-insensitive), or "".
  std::string header(const std::string& name) const;
  /// The path without the query.
  std::string path() const;
  /// The value of query parameter `name` (percent-decoded), or "".
  std::string query(const std::string& name) const;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

struct ServerHandlers {
  /// Answers an HTTP request; an exception it throws is answered 500.
  std::function<HttpResponse(const HttpRequest&)> http;
  /// Whether to accept a websocket handshake (its request: path, query, headers).
  std::function<bool(const HttpRequest&)> accept_socket;
  /// The first message a newly opened socket receives.
  std::function<std::string()> greeting;
};

class WebServer {
 public:
  /// `max_body`: requests with a longer body are refused (413) unread.
  WebServer(ServerHandlers handlers, std::size_t max_body);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// Binds `host` (an IP address) and `port` (0: any free one); returns the port bound.
  /// Throws std::runtime_error saying why it cannot.
  std::uint16_t listen(const std::string& host, std::uint16_t port);
  /// Serves until stop(), or until SIGINT or SIGTERM when `stop_on_signals`.
  void run(bool stop_on_signals);
  /// Ends run(); may be called from any thread.
  void stop();
  /// Sends `text` to every open socket (call it from a handler, on the serving thread).
  void broadcast(const std::string& text);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace olp::web
