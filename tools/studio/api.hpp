#pragma once
// The studio's JSON API (docs/studio.md): a thin adapter from HTTP requests to the Studio and
// its command window. Every request but the page itself carries the token; bad requests are
// 400 and change nothing; refused actions are 409 with the reason. Each change is pushed to
// every open page as a snapshot (state, program, log).

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/studio/commands.hpp"
#include "engine/studio/studio.hpp"
#include "tools/studio/web_server.hpp"

namespace olp::cli {

class StudioApi {
 public:
  /// `push` sends a message to every open page.
  StudioApi(studio::Studio& studio, std::string token, std::function<void(const std::string&)> push);

  web::HttpResponse handle(const web::HttpRequest& request);
  /// Whether a websocket handshake may open: /ws with the token.
  bool acceptSocket(const web::HttpRequest& request) const;
  /// What a page is sent when its socket opens and after every change.
  std::string snapshot() const;

  nlohmann::json stateJson() const;
  nlohmann::json programJson() const;

  /// The largest request body the server reads (bytes).
  static constexpr std::size_t kMaxBody = 64 * 1024;

 private:
  bool authorised(const web::HttpRequest& r) const;
  web::HttpResponse route(const web::HttpRequest& r);
  /// Runs a command a request built; 409 with `error` when refused.
  web::HttpResponse act(const studio::Command& c, bool program_answer);

  studio::Studio* studio_;
  studio::CommandWindow window_;
  std::string token_;
  std::function<void(const std::string&)> push_;
};

/// The studio's page (HTML, scripts inline).
const std::string& studioPage();

}  // namespace olp::cli
