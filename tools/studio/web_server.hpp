#pragma once
// One port that answers HTTP requests and keeps websockets open (websocketpp over standalone
// asio). This header shows no websocketpp or asio type: the library is compiled as C++17 in a
// target of its own (Debian's websocketpp 0.8.2 does not compile as C++20). Everything but an
// answer's long work runs on the thread that calls run(), so requests are handled one at a
// time; long work runs on a thread of its own while the server answers the rest.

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
  /// Long work (seconds): when set, the answer waits while `work` runs on a thread of its own
  /// and the server goes on answering other requests; the answer is then what `done` gives,
  /// called on the serving thread. `work` must touch nothing the serving thread uses.
  std::function<void()> work{};
  std::function<HttpResponse()> done{};
};

/// What a websocket message is to the queue of a page that reads slowly: a snapshot
/// supersedes every message before it; an update only the updates since the last snapshot.
/// A page whose queue is full gets, once it reads again, the latest of each.
enum class Message { Snapshot, Update };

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
  /// Sends `text` to every open socket (call it from a handler, on the serving thread). A
  /// socket with more than the queue's bytes not yet taken by its page is sent nothing more
  /// until it drains: what it misses collapses into the latest snapshot and update (`kind`),
  /// sent when it has room again; a socket that stays behind longer than the limit is closed.
  void broadcast(const std::string& text, Message kind = Message::Snapshot);
  /// The bound of each socket's queue (bytes) and how long a socket may stay behind.
  void limitSockets(std::size_t queue_bytes, double behind_seconds);
  /// The open sockets and the bytes queued for them, in the server's buffers and held back
  /// (for tests; call it from another thread than the serving one, while run() runs).
  std::pair<std::size_t, std::size_t> socketBacklog();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace olp::web
