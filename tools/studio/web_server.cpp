// Compiled as C++17 with ASIO_STANDALONE (see web_server.hpp).
#include "tools/studio/web_server.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <exception>
#include <chrono>
#include <future>
#include <map>
#include <stdexcept>
#include <thread>
#include <vector>

namespace olp::web {

namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

bool sameWord(const std::string& a, const std::string& b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](unsigned char x, unsigned char y) {
           return std::tolower(x) == std::tolower(y);
         });
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percentDecode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      const int hi = hexValue(s[i + 1]), lo = hexValue(s[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out += static_cast<char>(hi * 16 + lo);
        i += 2;
        continue;
      }
    }
    out += s[i] == '+' ? ' ' : s[i];
  }
  return out;
}

}  // namespace

std::string HttpRequest::header(const std::string& name) const {
  for (const auto& h : headers)
    if (sameWord(h.first, name)) return h.second;
  return "";
}

std::string HttpRequest::path() const { return resource.substr(0, resource.find('?')); }

std::string HttpRequest::query(const std::string& name) const {
  const size_t q = resource.find('?');
  if (q == std::string::npos) return "";
  std::string rest = resource.substr(q + 1);
  size_t start = 0;
  while (start <= rest.size()) {
    size_t end = rest.find('&', start);
    if (end == std::string::npos) end = rest.size();
    const std::string part = rest.substr(start, end - start);
    const size_t eq = part.find('=');
    if (percentDecode(part.substr(0, eq)) == name)
      return eq == std::string::npos ? "" : percentDecode(part.substr(eq + 1));
    start = end + 1;
  }
  return "";
}

// What a socket's page has not been sent yet because its queue was full: the latest
// snapshot and the latest update after it.
struct Held {
  std::string snapshot, update;
  std::chrono::steady_clock::time_point since;  ///< when it fell behind
  bool empty() const { return snapshot.empty() && update.empty(); }
  std::size_t size() const { return snapshot.size() + update.size(); }
};

struct WebServer::Impl {
  ServerHandlers handlers;
  asio::io_context io;
  Server server;
  std::map<Handle, Held, std::owner_less<Handle>> open;
  std::unique_ptr<asio::signal_set> signals;
  std::unique_ptr<asio::steady_timer> drain;  ///< while a socket is behind: its next look
  std::size_t queue_bytes = 1 << 20;
  std::chrono::steady_clock::duration behind = std::chrono::seconds(10);
  std::map<std::uint64_t, std::thread> workers;  ///< long work under way
  std::uint64_t next_worker = 0;

  static void write(Server::connection_ptr con, const HttpResponse& res) {
    con->set_status(static_cast<websocketpp::http::status_code::value>(res.status));
    con->replace_header("Content-Type", res.content_type);
    con->replace_header("Cache-Control", "no-store");
    // One request a connection: what a client pipelined after it, it sends again.
    con->replace_header("Connection", "close");
    con->set_body(res.body);
  }

  static HttpResponse failed() {
    return {500, "application/json", std::string("{\"error\": \"internal error\"}"), {}, {}};
  }

  // Sends what a socket can take now; a socket with a full queue holds the message back.
  void offer(const Handle& h, Held& held, const std::string& text, Message kind) {
    websocketpp::lib::error_code ec;
    Server::connection_ptr con = server.get_con_from_hdl(h, ec);
    if (ec) return;
    if (held.empty() && con->get_buffered_amount() < queue_bytes) {
      server.send(h, text, websocketpp::frame::opcode::text, ec);
      return;
    }
    if (held.empty()) held.since = std::chrono::steady_clock::now();
    if (kind == Message::Snapshot) {
      held.snapshot = text;
      held.update.clear();
    } else {
      held.update = text;
    }
    watch();
  }

  // Every few milliseconds while a socket is behind: send what it holds once it has room,
  // close it when it has been behind too long.
  void watch() {
    if (!drain) drain = std::make_unique<asio::steady_timer>(io);
    if (drain->expiry() > std::chrono::steady_clock::now()) return;  // already waiting
    drain->expires_after(std::chrono::milliseconds(20));
    drain->async_wait([this](const asio::error_code& ec) {
      if (ec) return;
      bool waiting = false;
      std::vector<Handle> late;
      for (auto& [h, held] : open) {
        if (held.empty()) continue;
        websocketpp::lib::error_code e;
        Server::connection_ptr con = server.get_con_from_hdl(h, e);
        if (e) continue;
        if (con->get_buffered_amount() < queue_bytes) {
          for (std::string* m : {&held.snapshot, &held.update})
            if (!m->empty()) server.send(h, *m, websocketpp::frame::opcode::text, e);
          held = Held{};
        } else if (std::chrono::steady_clock::now() - held.since > behind) {
          late.push_back(h);
        } else {
          waiting = true;
        }
      }
      for (const Handle& h : late) {
        websocketpp::lib::error_code e;
        Server::connection_ptr con = server.get_con_from_hdl(h, e);
        open.erase(h);  // freed now: its page has not read for too long
        if (!e) con->terminate(e);
      }
      if (waiting) watch();
    });
  }

  HttpRequest requestOf(Server::connection_ptr con) {
    HttpRequest r;
    r.method = con->get_request().get_method();
    r.resource = con->get_resource();
    r.body = con->get_request_body();
    for (const auto& h : con->get_request().get_headers()) r.headers.emplace_back(h.first, h.second);
    return r;
  }
};

WebServer::WebServer(ServerHandlers handlers, std::size_t max_body) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.handlers = std::move(handlers);
  m.server.clear_access_channels(websocketpp::log::alevel::all);
  m.server.clear_error_channels(websocketpp::log::elevel::all);
  m.server.init_asio(&m.io);
  m.server.set_reuse_addr(true);
  m.server.set_max_http_body_size(max_body);
  m.server.set_max_message_size(max_body);
  m.server.set_http_handler([this](Handle h) {
    Impl& mm = *impl_;
    Server::connection_ptr con = mm.server.get_con_from_hdl(h);
    const HttpRequest req = mm.requestOf(con);
    // websocketpp reads a body by the first number of Content-Length ("5, 7" for two of
    // them) and no chunks: such a request is not read as its sender meant, so it is refused.
    const std::string length = req.header("Content-Length");
    if (!std::all_of(length.begin(), length.end(), [](unsigned char c) { return std::isdigit(c); }))
      return Impl::write(con, {400, "application/json",
                               std::string("{\"error\": \"a request has one Content-Length\"}"), {}, {}});
    if (!req.header("Transfer-Encoding").empty())
      return Impl::write(con, {400, "application/json",
                               std::string("{\"error\": \"chunked requests are not read: send Content-Length\"}"),
                               {}, {}});
    HttpResponse res;
    try {
      res = mm.handlers.http(req);
    } catch (...) {
      res = Impl::failed();
    }
    if (!res.work) return Impl::write(con, res);
    // Long work: the answer waits on its thread while the server answers the rest.
    con->defer_http_response();
    const std::uint64_t id = mm.next_worker++;
    mm.workers.emplace(id, std::thread([this, con, id, work = std::move(res.work), done = std::move(res.done)]() {
      try {
        work();
      } catch (...) {
      }
      asio::post(impl_->io, [this, con, id, done]() {
        Impl& w = *impl_;
        HttpResponse r;
        try {
          r = done();
        } catch (...) {
          r = Impl::failed();
        }
        Impl::write(con, r);
        websocketpp::lib::error_code ec;
        con->send_http_response(ec);
        if (auto it = w.workers.find(id); it != w.workers.end()) {
          it->second.join();  // it has posted this and ends now
          w.workers.erase(it);
        }
      });
    }));
  });
  m.server.set_validate_handler([this](Handle h) {
    Impl& mm = *impl_;
    try {
      return mm.handlers.accept_socket(mm.requestOf(mm.server.get_con_from_hdl(h)));
    } catch (...) {
      return false;
    }
  });
  m.server.set_open_handler([this](Handle h) {
    Impl& mm = *impl_;
    mm.open.emplace(h, Held{});
    websocketpp::lib::error_code ec;
    std::string hello;
    try {
      hello = mm.handlers.greeting ? mm.handlers.greeting() : "";
    } catch (...) {
      hello.clear();
    }
    if (!hello.empty()) mm.server.send(h, hello, websocketpp::frame::opcode::text, ec);
  });
  m.server.set_close_handler([this](Handle h) { impl_->open.erase(h); });
  m.server.set_fail_handler([this](Handle h) { impl_->open.erase(h); });
  // Pages only listen; what they send is ignored.
  m.server.set_message_handler([](Handle, Server::message_ptr) {});
}

WebServer::~WebServer() {
  for (auto& [id, t] : impl_->workers)
    if (t.joinable()) t.join();  // long work under way ends first
}

void WebServer::limitSockets(std::size_t queue_bytes, double behind_seconds) {
  impl_->queue_bytes = queue_bytes;
  impl_->behind = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(behind_seconds));
}

std::pair<std::size_t, std::size_t> WebServer::socketBacklog() {
  std::promise<std::pair<std::size_t, std::size_t>> answer;
  asio::post(impl_->io, [this, &answer]() {
    Impl& m = *impl_;
    std::size_t bytes = 0;
    for (const auto& [h, held] : m.open) {
      websocketpp::lib::error_code ec;
      Server::connection_ptr con = m.server.get_con_from_hdl(h, ec);
      bytes += held.size() + (ec ? 0 : con->get_buffered_amount());
    }
    answer.set_value({m.open.size(), bytes});
  });
  return answer.get_future().get();
}

std::uint16_t WebServer::listen(const std::string& host, std::uint16_t port) {
  Impl& m = *impl_;
  websocketpp::lib::error_code ec;
  asio::error_code aec;
  const asio::ip::address addr = asio::ip::make_address(host, aec);
  if (aec) throw std::runtime_error("--host: expected an IP address, got '" + host + "'");
  m.server.listen(asio::ip::tcp::endpoint(addr, port), ec);
  if (ec) throw std::runtime_error("cannot listen on " + host + " port " + std::to_string(port) + ": " + ec.message());
  m.server.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept connections: " + ec.message());
  const auto local = m.server.get_local_endpoint(aec);
  if (aec) throw std::runtime_error("cannot read the port bound: " + aec.message());
  return local.port();
}

void WebServer::run(bool stop_on_signals) {
  Impl& m = *impl_;
  if (stop_on_signals) {
    m.signals = std::make_unique<asio::signal_set>(m.io, SIGINT, SIGTERM);
    m.signals->async_wait([this](const asio::error_code& ec, int) {
      if (!ec) stop();
    });
  }
  m.io.run();
}

void WebServer::stop() {
  asio::post(impl_->io, [this]() {
    Impl& m = *impl_;
    websocketpp::lib::error_code ec;
    m.server.stop_listening(ec);
    std::vector<Handle> open;
    for (const auto& [h, held] : m.open) open.push_back(h);
    for (const Handle& h : open) m.server.close(h, websocketpp::close::status::going_away, "server stopping", ec);
    m.open.clear();
    if (m.signals) m.signals->cancel();
    if (m.drain) m.drain->cancel();
    m.io.stop();
  });
}

void WebServer::broadcast(const std::string& text, Message kind) {
  Impl& m = *impl_;
  for (auto& [h, held] : m.open) m.offer(h, held, text, kind);
}

}  // namespace olp::web
