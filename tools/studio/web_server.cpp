// Compiled as C++17 with ASIO_STANDALONE (see web_server.hpp).
#include "tools/studio/web_server.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <exception>
#include <set>
#include <stdexcept>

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

struct WebServer::Impl {
  ServerHandlers handlers;
  asio::io_context io;
  Server server;
  std::set<Handle, std::owner_less<Handle>> open;
  std::unique_ptr<asio::signal_set> signals;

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
    HttpResponse res;
    try {
      res = mm.handlers.http(mm.requestOf(con));
    } catch (const std::exception& e) {
      res = {500, "application/json", std::string("{\"error\": \"internal error\"}")};
    } catch (...) {
      res = {500, "application/json", std::string("{\"error\": \"internal error\"}")};
    }
    con->set_status(static_cast<websocketpp::http::status_code::value>(res.status));
    con->replace_header("Content-Type", res.content_type);
    con->replace_header("Cache-Control", "no-store");
    con->set_body(res.body);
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
    mm.open.insert(h);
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

WebServer::~WebServer() = default;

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
    for (const Handle& h : std::set<Handle, std::owner_less<Handle>>(m.open))
      m.server.close(h, websocketpp::close::status::going_away, "server stopping", ec);
    m.open.clear();
    if (m.signals) m.signals->cancel();
    m.io.stop();
  });
}

void WebServer::broadcast(const std::string& text) {
  Impl& m = *impl_;
  for (const Handle& h : m.open) {
    websocketpp::lib::error_code ec;
    m.server.send(h, text, websocketpp::frame::opcode::text, ec);
  }
}

}  // namespace olp::web
