#pragma once
// The studio's JSON API (docs/studio.md): HTTP requests checked and turned into actions of the
// Studio and its command window, with the long work (compute, vet, export) on a thread of its
// own and the scene documents and the viewer's script served for the page. Every request but
// the page itself carries the token; bad requests are 400 and change nothing; refused actions
// are 409 with the reason. Each change is pushed to every open page as a snapshot (state,
// program, log).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/path/motion.hpp"
#include "engine/studio/commands.hpp"
#include "engine/vet/trace.hpp"
#include "engine/studio/studio.hpp"
#include "tools/studio/web_server.hpp"

namespace olp::cli {

class StudioApi {
 public:
  /// `push` sends a message to every open page (a snapshot, or an update of the state).
  StudioApi(studio::Studio& studio, std::string token,
            std::function<void(const std::string&, web::Message)> push);

  /// Answers a request. One whose Host is not one of the studio's names (127.0.0.1,
  /// localhost, ::1 and those allowHost adds) or whose Origin is not its own page is 403; text
  /// that is not UTF-8 is 400.
  web::HttpResponse handle(const web::HttpRequest& request);
  /// Takes `host` (the address served on) as one of the studio's names.
  void allowHost(const std::string& host);
  /// Whether a websocket handshake may open: /ws with the token.
  bool acceptSocket(const web::HttpRequest& request) const;
  /// What a page is sent when its socket opens, and after a change to the program or the cell:
  /// `{type: "snapshot", state, program, log}`.
  std::string snapshot() const;
  /// What pages are sent after a change of the live state alone (a jog, a slider):
  /// `{type: "state", state, log}` with only the log's new lines; `state`: the state's JSON
  /// text when the caller has it.
  std::string stateMessage(const std::string* state = nullptr);

  nlohmann::json stateJson() const;
  nlohmann::json programJson() const;
  /// The scene document (docs/view.md) of the cell now (motion null), or of a motion with
  /// its vet report and clearance curve.
  nlohmann::json sceneJson(const Motion* motion, const Report* report,
                           const std::vector<vet::CurveSample>* curve) const;
  /// The workspace map at the tool's height (Studio::workspaceMap), for the floor.
  nlohmann::json workspaceJson() const;

  /// The largest request body the server reads (bytes).
  static constexpr std::size_t kMaxBody = 64 * 1024;

 private:
  /// The token, from the X-Olp-Token header (or, for a websocket, the `token` parameter).
  bool authorised(const web::HttpRequest& r, bool socket) const;
  /// Whether the request's Host is one of this studio's names and its Origin, if any, is the
  /// studio's own page.
  bool fromHere(const web::HttpRequest& r) const;
  web::HttpResponse route(const web::HttpRequest& r);
  /// The API: each request's path, whether it is a POST (else a GET), and its handler, which
  /// gets the request's body (an object; empty for a GET).
  struct Route {
    std::string path;
    bool post;
    web::HttpResponse (StudioApi::*handle)(const nlohmann::json& body);
  };
  static const std::vector<Route>& routes();
  web::HttpResponse getState(const nlohmann::json& body);
  web::HttpResponse getProgram(const nlohmann::json& body);
  web::HttpResponse getLog(const nlohmann::json& body);
  web::HttpResponse getScene(const nlohmann::json& body);
  web::HttpResponse getWorkspace(const nlohmann::json& body);
  web::HttpResponse postJoints(const nlohmann::json& body);
  web::HttpResponse postJog(const nlohmann::json& body);
  web::HttpResponse postGoto(const nlohmann::json& body);
  web::HttpResponse postMode(const nlohmann::json& body);
  web::HttpResponse postHold(const nlohmann::json& body);
  web::HttpResponse postPoints(const nlohmann::json& body);
  web::HttpResponse postPath(const nlohmann::json& body);
  web::HttpResponse postVet(const nlohmann::json& body);
  web::HttpResponse postExport(const nlohmann::json& body);
  web::HttpResponse postSave(const nlohmann::json& body);
  web::HttpResponse postCommand(const nlohmann::json& body);
  web::HttpResponse postObject(const nlohmann::json& body);
  web::HttpResponse postUndo(const nlohmann::json& body);
  web::HttpResponse postRedo(const nlohmann::json& body);
  web::HttpResponse getCommands(const nlohmann::json& body);
  /// Runs a command a request built; 409 with `error` when refused.
  web::HttpResponse act(const studio::Command& c, bool program_answer);
  /// Long work (compute, vet, export) on copies of the cell and the program, and what its
  /// answer is made of.
  struct Job {
    Cell cell;
    Program program;
    studio::Command command;
    studio::Reply reply;
    nlohmann::json out;
  };
  /// Runs `c` aside (web::HttpResponse::work): `heavy` builds the answer's JSON from the job
  /// on its thread, `finish` the answer on the serving thread. One at a time: 503 while
  /// another runs.
  web::HttpResponse aside(const studio::Command& c, std::function<void(Job&)> heavy,
                          std::function<web::HttpResponse(Job&)> finish);
  /// Tells every page what changed: the snapshot when the program or the cell did, else the
  /// state and the new log lines (`state`: its JSON text, when the caller has it).
  void push(const std::string* state = nullptr);

  studio::Studio* studio_;
  studio::CommandWindow window_;
  std::string token_;
  std::vector<std::string> hosts_ = {"127.0.0.1", "localhost", "::1"};  ///< lower case
  std::function<void(const std::string&, web::Message)> push_;
  std::string busy_;  ///< the long work under way (its command line), or ""
  std::uint64_t pushed_revision_ = 0;  ///< the studio's revision the pages have
  std::size_t pushed_log_ = 0;         ///< the log lines the pages have
};

/// The studio's page (HTML, scripts inline).
const std::string& studioPage();

}  // namespace olp::cli
