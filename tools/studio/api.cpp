#include "tools/studio/api.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <string_view>
#include <cmath>
#include <filesystem>
#include <memory>
#include <variant>
#include <stdexcept>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"
#include "engine/path/motion.hpp"
#include "engine/report/report.hpp"
#include "engine/scene/html.hpp"
#include "engine/scene/scene.hpp"
#include "engine/viewer/viewer_assets.hpp"
#include "engine/vet/vet.hpp"
#include "tools/common.hpp"

namespace olp::cli {

namespace {

using nlohmann::json;
using Cmd = studio::Command;
using Op = Cmd::Op;

// A request that is not one: answered 400, nothing changed.
struct BadRequest : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// JSON text of an answer or a message. A byte that is not UTF-8 (a file name in another
// encoding) is written as U+FFFD: an answer is never lost to the bytes of a name.
std::string dumpJson(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

web::HttpResponse answer(int status, const json& body) {
  return {status, "application/json", dumpJson(body)};
}

// Where `s` stops being UTF-8 (its size when it is): shortest forms only, no surrogates.
std::size_t utf8End(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (n == 0 || (n == 2 && c < 0xc2) || (n == 4 && c > 0xf4) || i + n > s.size()) return i;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return i;
    const auto c1 = static_cast<unsigned char>(n > 1 ? s[i + 1] : 0);
    if ((c == 0xe0 && c1 < 0xa0) || (c == 0xed && c1 >= 0xa0) || (c == 0xf0 && c1 < 0x90) ||
        (c == 0xf4 && c1 >= 0x90))
      return i;
    i += n;
  }
  return s.size();
}

// A request's text is UTF-8: where it is not, 400 saying where.
void requireUtf8(std::string_view s, const char* where) {
  const std::size_t at = utf8End(s);
  if (at < s.size())
    throw BadRequest(fmt::format("the request's {} is not UTF-8: byte 0x{:02X} at offset {}", where,
                                 static_cast<unsigned char>(s[at]), at));
}

// The host a Host header or an Origin's authority names, without its port.
std::string hostOf(std::string_view authority) {
  if (authority.starts_with('[')) {
    const std::size_t end = authority.find(']');
    return end == std::string_view::npos ? std::string() : std::string(authority.substr(1, end - 1));
  }
  const std::size_t colon = authority.find(':');
  if (colon != std::string_view::npos && authority.find(':', colon + 1) != std::string_view::npos)
    return std::string(authority);  // a bare IPv6 address
  return std::string(authority.substr(0, colon));
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

web::HttpResponse error(int status, const std::string& message, json extra = json::object()) {
  extra["error"] = message;
  return answer(status, extra);
}

json parseBody(const web::HttpRequest& r) {
  if (r.body.empty()) return json::object();
  json j;
  try {
    j = json::parse(r.body);
  } catch (const json::exception& e) {  // a syntax error, or a number out of range (1e999)
    throw BadRequest(fmt::format("malformed JSON: {}", e.what()));
  }
  if (!j.is_object()) throw BadRequest("expected a JSON object");
  return j;
}

double number(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw BadRequest(fmt::format("{}: expected \"{}\" (a number)", where, key));
  const json& v = j[key];
  if (!v.is_number()) throw BadRequest(fmt::format("{}: \"{}\" must be a number", where, key));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw BadRequest(fmt::format("{}: \"{}\" must be finite", where, key));
  return d;
}

std::optional<double> optionalNumber(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return number(j, key, where);
}

std::string text(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string())
    throw BadRequest(fmt::format("{}: expected \"{}\" (a string)", where, key));
  std::string t = j[key].get<std::string>();
  if (t.find('\0') != std::string::npos)
    throw BadRequest(fmt::format("{}: \"{}\" holds a NUL character", where, key));
  return t;
}

bool flag(const json& j, const char* key, const std::string& where, bool fallback = false) {
  if (!j.contains(key) || j[key].is_null()) return fallback;
  if (!j[key].is_boolean()) throw BadRequest(fmt::format("{}: \"{}\" must be true or false", where, key));
  return j[key].get<bool>();
}

// A point index (0-based) into the program, or -1 for the current one.
int pointIndex(const json& j, const std::string& where) {
  if (!j.contains("index") || j["index"].is_null()) return -1;
  if (!j["index"].is_number_integer() || j["index"].get<long>() < 0 || j["index"].get<long>() > 100000)
    throw BadRequest(fmt::format("{}: \"index\" must be a point index 0, 1, ...", where));
  return static_cast<int>(j["index"].get<long>());
}

json poseRows(const Pose& X) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) rows.push_back(X.matrix()(r, c));
  return rows;
}

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string fileName(const std::string& path) {
  return path.empty() ? std::string() : std::filesystem::path(path).filename().string();
}

}  // namespace

StudioApi::StudioApi(studio::Studio& s, std::string token,
                     std::function<void(const std::string&, web::Message)> push)
    : studio_(&s), window_(s), token_(std::move(token)), push_(std::move(push)),
      pushed_revision_(s.revision()) {}

json StudioApi::stateJson() const {
  const studio::Studio& s = *studio_;
  const auto& st = s.state();
  const auto c = s.controller();
  const auto l = s.label();
  json j;
  j["joints"] = std::vector<double>(st.q.data(), st.q.data() + st.q.size());
  j["gripper"] = st.grip;
  j["controller"] = {{"x", c.x}, {"y", c.y}, {"z", c.z}, {"pitch", c.pitch}, {"roll", c.roll}};
  j["tool_pose"] = poseRows(s.toolPose());
  const auto& cl = s.clearance();
  if (cl.valid)
    j["clearance"] = {{"distance", cl.distance}, {"bodies", cl.bodies}, {"points", {vec(cl.p_A), vec(cl.p_B)}},
                      {"limit", s.cell().checks.clearance}};
  else
    j["clearance"] = {{"distance", nullptr}, {"bodies", json::array()}, {"limit", s.cell().checks.clearance}};
  j["point"] = l.point;
  j["segment"] = l.segment;
  j["via"] = l.via;
  j["current"] = st.current;
  j["dirty"] = s.dirty();
  j["program_dirty"] = st.program_dirty;
  j["cell_dirty"] = st.cell_dirty;
  j["frame"] = st.frame == studio::Frame::Tool ? "tool" : "world";
  j["wrist_compensation"] = st.wrist_compensation;
  j["guard"] = st.guard;
  json held = json::array(), objects = json::array();
  for (size_t i = 0; i < s.cell().objects.size(); ++i) {
    const Object& o = s.cell().objects[i];
    if (st.held[i]) held.push_back(o.name);
    const XyzRzyx p = xyzRzyxFromPose(st.X_SO[i]);
    const XyzRzyx p0 = xyzRzyxFromPose(o.X_SO);
    objects.push_back({{"name", o.name},
                       {"fixed", o.physics.fixed},
                       {"held", static_cast<bool>(st.held[i])},
                       {"pose", {p.x, p.y, p.z, p.r.rz, p.r.ry, p.r.rx}},
                       {"initial", {p0.x, p0.y, p0.z, p0.r.rz, p0.r.ry, p0.r.rx}}});
  }
  j["held"] = held;
  j["objects"] = objects;
  json poses = json::object();
  for (const auto& [name, X] : s.bodyPoses()) poses[name] = poseRows(X);
  j["poses"] = poses;
  const RobotModel& m = s.robot().model;
  json joints = json::array();
  for (const Joint& jt : m.joints) joints.push_back({{"name", jt.name}, {"min", jt.min}, {"max", jt.max}});
  j["limits"] = {{"joints", joints}, {"gripper", m.gripper.stroke}};
  return j;
}

json StudioApi::programJson() const {
  const studio::Studio& s = *studio_;
  const Program& p = s.program();
  json pts = json::array();
  for (size_t k = 0; k < p.points.size(); ++k) {
    const ProgramPoint& pt = p.points[k];
    const RobotModel& m = s.robot().model;
    JointVector q(m.dof());
    for (int j = 0; j < m.dof(); ++j) q[j] = pt.joints[static_cast<size_t>(j)];
    const auto c = robots::controllerPosition(m, q, s.robot().X_WT);
    json hold = json::array();
    if (k < p.held.size())
      for (size_t i = 0; i < p.held[k].size() && i < s.cell().objects.size(); ++i)
        if (p.held[k][i]) hold.push_back(s.cell().objects[i].name);
    pts.push_back({{"number", pt.number},
                   {"segment", pt.segment},
                   {"via", pt.via},
                   {"speed", pt.speed},
                   {"accel", pt.accel_high ? "H" : "L"},
                   {"joints", pt.joints},
                   {"grip", pt.grip},
                   {"interp", std::string(1, pt.interp)},
                   {"line_steps", pt.line_steps},
                   {"controller", {{"x", c.x}, {"y", c.y}, {"z", c.z}, {"pitch", c.pitch}, {"roll", c.roll}}},
                   {"hold", hold}});
  }
  return {{"path", p.path}, {"cell", s.cell().path}, {"points", pts}};
}

std::string StudioApi::snapshot() const {
  json log = json::array();
  const auto& l = window_.log();
  for (size_t i = l.size() > 200 ? l.size() - 200 : 0; i < l.size(); ++i)
    log.push_back({{"line", l[i].line}, {"ok", l[i].ok}, {"text", l[i].text}});
  return dumpJson({{"type", "snapshot"}, {"state", stateJson()}, {"program", programJson()}, {"log", log}});
}

std::string StudioApi::stateMessage(const std::string* state) {
  const auto& l = window_.log();
  const std::size_t fresh = std::min(window_.logged() - pushed_log_, l.size());
  json log = json::array();
  for (size_t i = l.size() - fresh; i < l.size(); ++i)
    log.push_back({{"line", l[i].line}, {"ok", l[i].ok}, {"text", l[i].text}});
  pushed_log_ = window_.logged();
  return R"({"type":"state","state":)" + (state ? *state : dumpJson(stateJson())) + R"(,"log":)" +
         dumpJson(log) + "}";
}

void StudioApi::push(const std::string* state) {
  if (studio_->revision() != pushed_revision_) {
    pushed_revision_ = studio_->revision();
    pushed_log_ = window_.logged();
    push_(snapshot(), web::Message::Snapshot);
    return;
  }
  push_(stateMessage(state), web::Message::Update);
}

namespace {

// The scene document of a motion of `program` in `cell`, with its vet report and clearance
// curve when it has them.
json motionScene(const Cell& cell, const Program& program, const Motion& motion, const Report* report,
                 const std::vector<vet::CurveSample>* curve) {
  scene::SceneOptions o;
  o.report = report;
  o.curve = curve;
  o.cell_name = fileName(cell.path);
  o.program_name = fileName(program.path);
  return scene::sceneDocument(cell, motion, o);
}

}  // namespace

json StudioApi::sceneJson(const Motion* motion, const Report* report,
                          const std::vector<vet::CurveSample>* curve) const {
  const studio::Studio& s = *studio_;
  if (motion) return motionScene(s.cell(), s.program(), *motion, report, curve);
  scene::SceneOptions o;
  o.cell_name = fileName(s.cell().path);
  o.program_name = fileName(s.program().path);
  return scene::stateDocument(s.cell(), s.cellState(), o);
}

// Long work on copies of the cell and the program, on a thread of its own: the server goes on
// answering jogs and the state meanwhile. `heavy` makes the answer's JSON there too (from the
// copies); `finish` completes it on the serving thread, where the live state may be read.
web::HttpResponse StudioApi::aside(const Cmd& c, std::function<void(Job&)> heavy,
                                   std::function<web::HttpResponse(Job&)> finish) {
  if (!busy_.empty())
    return error(503, fmt::format("busy: '{}' is still running; ask again when it has answered", busy_));
  busy_ = c.line();
  auto job = std::make_shared<Job>(Job{studio_->cell(), studio_->program(), c, {}, json::object()});
  web::HttpResponse res;
  res.work = [job, heavy = std::move(heavy), robot_code = studio_->robotCode()]() {
    try {
      job->reply = studio::CommandWindow::performAside(job->command, job->cell, job->program, robot_code);
      if (job->reply.ok || job->reply.report) heavy(*job);
    } catch (const std::exception& e) {
      job->reply.ok = false;
      job->reply.text = fmt::format("{} failed: {}", job->command.line(), e.what());
    }
  };
  res.done = [this, job, finish = std::move(finish)]() {
    busy_.clear();
    window_.log(job->command, job->reply);
    push();
    return finish(*job);
  };
  return res;
}

json StudioApi::workspaceJson() const {
  const studio::WorkspaceMap m = studio_->workspaceMap();
  if (!m.valid) return {{"valid", false}};
  return {{"valid", true},
          {"z", m.z},
          {"pitch", m.pitch},
          {"centre", vec(m.centre)},
          {"intervals", m.intervals},
          {"theta", {m.theta_from, m.theta_to}},
          {"floor", studio_->cell().floor_z ? json(*studio_->cell().floor_z) : json(0.0)}};
}

bool StudioApi::authorised(const web::HttpRequest& r, bool socket) const {
  // The token comes in a header; only a websocket, which cannot set one, names it in its URL.
  const std::string given = !r.header("X-Olp-Token").empty() ? r.header("X-Olp-Token")
                            : socket                         ? r.query("token")
                                                             : std::string();
  if (given.size() != token_.size()) return false;
  unsigned diff = 0;
  for (size_t i = 0; i < given.size(); ++i) diff |= static_cast<unsigned char>(given[i] ^ token_[i]);
  return diff == 0;
}

bool StudioApi::acceptSocket(const web::HttpRequest& r) const {
  return r.path() == "/ws" && fromHere(r) && authorised(r, true);
}

web::HttpResponse StudioApi::act(const Cmd& c, bool program_answer) {
  const studio::Reply r = window_.execute(c);
  // The state is written once, for the answer and for the pages: a jog's whole cost.
  const std::string state = dumpJson(stateJson());
  push(&state);
  if (r.ok && !program_answer) return {200, "application/json", state};
  json body = {{"state", json::parse(state)}};
  if (program_answer) body["program"] = programJson();
  if (!r.ok) return error(409, r.text, body);
  return answer(200, body);
}

void StudioApi::allowHost(const std::string& host) { hosts_.push_back(lower(host)); }

bool StudioApi::fromHere(const web::HttpRequest& r) const {
  const std::string host = r.header("Host");
  if (host.empty() || std::find(hosts_.begin(), hosts_.end(), lower(hostOf(host))) == hosts_.end())
    return false;
  // A page of another site (or a file) that sends a request here names its own origin.
  const std::string origin = r.header("Origin");
  return origin.empty() || lower(origin) == "http://" + lower(host);
}

web::HttpResponse StudioApi::handle(const web::HttpRequest& r) {
  try {
    if (!fromHere(r))
      return error(403, "this studio answers only its own pages (Host and Origin 127.0.0.1, "
                        "localhost or the --host given)");
    requireUtf8(r.resource, "target");
    requireUtf8(r.body, "body");
    return route(r);
  } catch (const BadRequest& e) {
    return error(400, e.what());
  } catch (const json::exception& e) {
    return error(400, fmt::format("bad request: {}", e.what()));
  } catch (const InputError& e) {
    push();
    return error(409, e.what());
  }
}

const std::vector<StudioApi::Route>& StudioApi::routes() {
  static const std::vector<Route> table = {
      {"/api/state", false, &StudioApi::getState},
      {"/api/program", false, &StudioApi::getProgram},
      {"/api/log", false, &StudioApi::getLog},
      {"/api/scene", false, &StudioApi::getScene},
      {"/api/workspace", false, &StudioApi::getWorkspace},
      {"/api/joints", true, &StudioApi::postJoints},
      {"/api/jog", true, &StudioApi::postJog},
      {"/api/goto", true, &StudioApi::postGoto},
      {"/api/mode", true, &StudioApi::postMode},
      {"/api/hold", true, &StudioApi::postHold},
      {"/api/points", true, &StudioApi::postPoints},
      {"/api/path", true, &StudioApi::postPath},
      {"/api/vet", true, &StudioApi::postVet},
      {"/api/export", true, &StudioApi::postExport},
      {"/api/save", true, &StudioApi::postSave},
      {"/api/command", true, &StudioApi::postCommand},
      {"/api/object", true, &StudioApi::postObject},
      {"/api/undo", true, &StudioApi::postUndo},
      {"/api/redo", true, &StudioApi::postRedo},
      {"/api/commands", false, &StudioApi::getCommands},
  };
  return table;
}

web::HttpResponse StudioApi::route(const web::HttpRequest& r) {
  const std::string path = r.path();
  if (path == "/" || path == "/index.html") {
    if (r.method != "GET") return error(405, "GET only");
    return {200, "text/html; charset=utf-8", studioPage()};
  }
  if (path == "/viewer.js") {  // the 3D view, the same bundle the reports carry
    if (r.method != "GET") return error(405, "GET only");
    return {200, "text/javascript; charset=utf-8", std::string(scene::viewerBundle())};
  }
  if (path.rfind("/api/", 0) != 0) return error(404, "no such page: " + path);
  if (!authorised(r, false)) return error(403, "missing or wrong token (the X-Olp-Token header)");
  const bool get = r.method == "GET", post = r.method == "POST";
  if (!get && !post) return error(405, "GET or POST only");
  const auto found = std::find_if(routes().begin(), routes().end(), [&](const Route& x) { return x.path == path; });
  // A GET of anything but the GET routes is a wrong method, as before the table.
  if ((found == routes().end() && get) || (found != routes().end() && found->post != post))
    throw BadRequest(fmt::format("{} {}: wrong method", r.method, path));
  const json body = post ? parseBody(r) : json::object();
  if (found == routes().end()) return error(404, "no such request: " + path);
  return (this->*(found->handle))(body);
}

web::HttpResponse StudioApi::getState(const json& /*body*/) {
  return answer(200, stateJson());
}

web::HttpResponse StudioApi::getProgram(const json& /*body*/) {
  return answer(200, programJson());
}

web::HttpResponse StudioApi::getLog(const json& /*body*/) {
  return {200, "application/json", snapshot()};
}

web::HttpResponse StudioApi::getScene(const json& /*body*/) {
  return answer(200, sceneJson(nullptr, nullptr, nullptr));
}

web::HttpResponse StudioApi::getWorkspace(const json& /*body*/) {
  return answer(200, workspaceJson());
}

web::HttpResponse StudioApi::postJoints(const json& body) {
  studio::Studio& s = *studio_;
  const std::string w = "joints";
  if (!body.contains("joints") || !body["joints"].is_array())
    throw BadRequest("joints: expected \"joints\" (an array of numbers)");
  const json& arr = body["joints"];
  const int dof = s.robot().model.dof();
  if (static_cast<int>(arr.size()) != dof)
    throw BadRequest(fmt::format("joints: expected {} values, got {}", dof, arr.size()));
  Cmd c;
  c.op = Op::Joints;
  for (const json& v : arr) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw BadRequest("joints: every value must be a finite number");
    c.values.push_back(v.get<double>());
  }
  c.grip = optionalNumber(body, "gripper", w);
  // Logged as the smallest command that says it: `grip 30` when only the gripper changes,
  // `j2 30` when only one joint does.
  // (A slider gives back what it was set to within rounding: closer than kSame is not moved.)
  constexpr double kSame = 1e-9;
  std::vector<int> moved;
  for (int j = 0; j < dof; ++j)
    if (std::abs(c.values[static_cast<size_t>(j)] - s.state().q[j]) > kSame) moved.push_back(j);
  const bool grip_moved = c.grip && std::abs(*c.grip - s.state().grip) > kSame;
  if (moved.empty() && grip_moved) {
    Cmd g;
    g.op = Op::Grip;
    g.values = {*c.grip};
    return act(g, false);
  }
  if (moved.size() == 1 && !grip_moved) {
    Cmd one;
    one.op = Op::Joint;
    one.index = moved.front();
    one.values = {c.values[static_cast<size_t>(moved.front())]};
    return act(one, false);
  }
  return act(c, false);
}

web::HttpResponse StudioApi::postJog(const json& body) {
  const std::string w = "jog";
  Cmd c;
  const std::string axis = text(body, "axis", w);
  const double delta = number(body, "delta", w);
  if (axis.size() == 2 && axis[0] == 'j' && axis[1] >= '1' && axis[1] <= '6') {
    c.op = Op::JogJoint;
    c.index = axis[1] - '1';
  } else {
    c.op = Op::Jog;
    if (axis == "x") c.axis = studio::Axis::X;
    else if (axis == "y") c.axis = studio::Axis::Y;
    else if (axis == "z") c.axis = studio::Axis::Z;
    else if (axis == "pitch") c.axis = studio::Axis::Pitch;
    else if (axis == "roll") c.axis = studio::Axis::Roll;
    else throw BadRequest(fmt::format("jog: \"axis\" must be x, y, z, pitch, roll or j1..j6, got '{}'", axis));
    if (body.contains("frame")) {
      const std::string f = text(body, "frame", w);
      if (f != "world" && f != "tool") throw BadRequest("jog: \"frame\" must be \"world\" or \"tool\"");
      c.frame = f == "tool" ? studio::Frame::Tool : studio::Frame::World;
    }
    if (body.contains("wrist_compensation")) c.wrist = flag(body, "wrist_compensation", w);
  }
  c.values = {delta};
  return act(c, false);
}

web::HttpResponse StudioApi::postGoto(const json& body) {
  if (!body.contains("controller") || !body["controller"].is_object())
    throw BadRequest("goto: expected \"controller\": {x, y, z, pitch, roll}");
  Cmd c;
  c.op = Op::Goto;
  for (const char* k : {"x", "y", "z", "pitch", "roll"}) c.values.push_back(number(body["controller"], k, "goto"));
  return act(c, false);
}

web::HttpResponse StudioApi::postMode(const json& body) {
  Cmd c;
  c.op = Op::Mode;
  if (body.contains("frame")) {
    const std::string f = text(body, "frame", "mode");
    if (f != "world" && f != "tool") throw BadRequest("mode: \"frame\" must be \"world\" or \"tool\"");
    c.frame = f == "tool" ? studio::Frame::Tool : studio::Frame::World;
  }
  if (body.contains("wrist_compensation")) c.wrist = flag(body, "wrist_compensation", "mode");
  if (!c.frame && !c.wrist) throw BadRequest("mode: expected \"frame\" or \"wrist_compensation\"");
  if (c.frame && c.wrist) {  // two lines in the log, as two presses
    Cmd f = c;
    f.wrist.reset();
    (void)window_.execute(f);
    c.frame.reset();
  }
  return act(c, false);
}

web::HttpResponse StudioApi::postHold(const json& body) {
  Cmd c;
  c.op = flag(body, "held", "hold", true) ? Op::Hold : Op::Release;
  c.names = {text(body, "object", "hold")};
  return act(c, false);
}

web::HttpResponse StudioApi::postPoints(const json& body) {
  studio::Studio& s = *studio_;
  const std::string w = "points";
  const std::string action = text(body, "action", w);
  const int index = pointIndex(body, w);
  Cmd c;
  if (action == "add" || action == "via") c.op = action == "add" ? Op::Add : Op::Via;
  else if (action == "insert") c.op = Op::Insert, c.flag = flag(body, "via", w);
  else if (action == "replace") c.op = Op::Replace;
  else if (action == "delete") c.op = Op::Delete;
  else if (action == "up") c.op = Op::Up;
  else if (action == "down") c.op = Op::Down;
  else if (action == "select") c.op = Op::Point;
  else if (action == "set") c.op = Op::State;  // only the settings below
  else
    throw BadRequest(fmt::format(
        "points: \"action\" must be add, via, insert, replace, delete, up, down, select or set, got '{}'",
        action));
  if ((c.op == Op::Insert || c.op == Op::Point) && index < 0)
    throw BadRequest(fmt::format("points: {} needs \"index\"", action));
  c.index = index;
  const auto speed = optionalNumber(body, "speed", w);
  if (speed && (*speed != std::floor(*speed) || *speed < 0 || *speed > 9))
    throw BadRequest("points: \"speed\" must be a level 0..9");
  std::optional<bool> accel;
  if (body.contains("accel") && !body["accel"].is_null()) {
    const std::string a = text(body, "accel", w);
    if (a != "H" && a != "L") throw BadRequest("points: \"accel\" must be \"H\" or \"L\"");
    accel = a == "H";
  }
  std::optional<std::vector<std::string>> hold;
  if (body.contains("hold") && !body["hold"].is_null()) {
    if (!body["hold"].is_array()) throw BadRequest("points: \"hold\" must be an array of object names");
    hold.emplace();
    for (const json& n : body["hold"]) {
      if (!n.is_string()) throw BadRequest("points: \"hold\" must be an array of object names");
      hold->push_back(n.get<std::string>());
    }
  }
  std::optional<char> move;
  int line_steps = 0;
  if (body.contains("move") && !body["move"].is_null()) {
    const std::string mv = text(body, "move", w);
    if (mv != "J" && mv != "L") throw BadRequest("points: \"move\" must be \"J\" or \"L\"");
    move = mv[0];
    if (const auto k = optionalNumber(body, "k", w)) {
      if (*k != std::floor(*k) || *k < 0 || *k > ProgramPoint::kMaxLineSteps)
        throw BadRequest(fmt::format("points: \"k\" must be a whole number 0..{}", ProgramPoint::kMaxLineSteps));
      line_steps = static_cast<int>(*k);
    }
  }
  if (c.op == Op::State && !speed && !accel && !hold && !move)
    throw BadRequest("points: set needs \"speed\", \"accel\", \"hold\" or \"move\"");
  if (c.op != Op::State) {
    const studio::Reply r = window_.execute(c);
    if (!r.ok) {
      push();
      return error(409, r.text, {{"state", stateJson()}, {"program", programJson()}});
    }
  }
  // The settings apply to the point just made or named.
  const int at = c.op == Op::State ? index : s.state().current;
  if (speed) {
    Cmd sp;
    sp.op = Op::Speed;
    sp.index = at;
    sp.values = {*speed};
    const studio::Reply r = window_.execute(sp);
    if (!r.ok) return error(409, r.text, {{"state", stateJson()}, {"program", programJson()}});
  }
  if (accel) {
    Cmd ac;
    ac.op = Op::Accel;
    ac.index = at;
    ac.flag = *accel;
    const studio::Reply r = window_.execute(ac);
    if (!r.ok) return error(409, r.text, {{"state", stateJson()}, {"program", programJson()}});
  }
  if (move) {
    Cmd mv;
    mv.op = Op::Move;
    mv.index = at;
    mv.flag = *move == 'L';
    mv.values = {static_cast<double>(line_steps)};
    const studio::Reply r = window_.execute(mv);
    if (!r.ok) return error(409, r.text, {{"state", stateJson()}, {"program", programJson()}});
  }
  if (hold) {
    Cmd h;
    h.op = Op::PointHold;
    h.index = at < 0 ? 0 : at;
    h.names = *hold;
    const studio::Reply r = window_.execute(h);
    if (!r.ok) return error(409, r.text, {{"state", stateJson()}, {"program", programJson()}});
  }
  push();
  return answer(200, {{"state", stateJson()}, {"program", programJson()}});
}

web::HttpResponse StudioApi::postPath(const json& /*body*/) {
  Cmd c;
  c.op = Op::Compute;
  return aside(
      c,
      [](Job& j) {
        const Motion motion(j.cell, j.program, *j.reply.path);
        j.out = {{"path", pathJson(*j.reply.path, j.program, j.cell.robots.front().model, j.cell.path,
                                   j.program.path)},
                 {"scene", motionScene(j.cell, j.program, motion, nullptr, nullptr)}};
      },
      [](Job& j) { return j.reply.ok ? answer(200, j.out) : error(409, j.reply.text); });
}

web::HttpResponse StudioApi::postVet(const json& body) {
  Cmd c;
  c.op = Op::Vet;
  if (const auto cl = optionalNumber(body, "clearance", "vet")) {
    vet::VetSettings check;  // the command line's rule, answered 400 before anything runs
    try {
      vet::overrideClearance(check, *cl, "vet: \"clearance\"");
    } catch (const InputError& e) {
      throw BadRequest(e.what());
    }
    c.values = {*cl};
  }
  const bool strict = flag(body, "strict", "vet");
  // "html": the report's page (as `olp vet --html` writes it) into that file too.
  std::string html;
  if (body.contains("html") && !body["html"].is_null()) {
    html = text(body, "html", "vet");
    if (html.empty()) throw BadRequest("vet: \"html\" must name a file");
  }
  return aside(
      c,
      [strict, html](Job& j) {
        const Report& rep = *j.reply.report;
        j.out = {{"report", json::parse(reportJson(rep))},
                 {"verdict", rep.verdict()},
                 {"passes", rep.passes(strict)},
                 {"text", j.reply.text},
                 {"scene", motionScene(j.cell, j.program, j.reply.trace->motion, &rep, &j.reply.trace->curve)}};
        if (html.empty()) return;
        HtmlSettings hs;
        hs.view = scene::viewerSection(j.out["scene"]);
        const studio::Result w = studio::writeTextFile(html, reportHtml(rep, *j.reply.trace, hs), "report");
        j.reply.ok = w.ok;
        j.reply.text = w.message;
        if (w.ok) j.reply.written = {html};
        j.out["written"] = j.reply.written;
      },
      [](Job& j) { return j.reply.ok ? answer(200, j.out) : error(409, j.reply.text); });
}

web::HttpResponse StudioApi::postExport(const json& body) {
  Cmd c;
  c.op = Op::Export;
  c.name = text(body, "dialect", "export");
  c.flag = flag(body, "force", "export");
  if (body.contains("file") && !body["file"].is_null()) {
    c.text = text(body, "file", "export");
    if (c.text.empty()) throw BadRequest("export: \"file\" must name a file");
  }
  return aside(
      c, [](Job& j) { j.out["report"] = json::parse(reportJson(*j.reply.report)); },
      [](Job& j) {
        if (!j.reply.ok) return error(409, j.reply.text, j.out);
        j.out["code"] = *j.reply.code;
        j.out["dialect"] = j.command.name;
        j.out["written"] = j.reply.written;
        return answer(200, j.out);
      });
}

web::HttpResponse StudioApi::postSave(const json& body) {
  studio::Studio& s = *studio_;
  // Each of "program" and "cell": a file name, or true for the file it came from.
  auto target = [&](const char* what) -> std::optional<std::string> {
    if (!body.contains(what) || body[what].is_null() || body[what] == false) return std::nullopt;
    if (body[what] == true) return std::string();
    return text(body, what, "save");
  };
  const auto program = target("program"), cell = target("cell");
  Cmd c;
  if (program && cell) {  // both or neither
    c.op = Op::SaveAll;
    c.name = program->empty() ? s.program().path : *program;
    c.text = cell->empty() ? s.cell().path : *cell;
    if (c.name.empty() || c.text.empty())
      throw BadRequest("save: both files need a name (the program or the cell has none yet)");
  } else if (cell) {
    c.op = Op::SaveCell;
    c.name = *cell;
  } else {  // a bare save writes the program
    c.op = Op::Save;
    c.name = program.value_or("");
  }
  const studio::Reply r = window_.execute(c);
  push();
  if (!r.ok) return error(409, r.text, {{"written", json::array()}});
  return answer(200, {{"written", r.written}, {"done", r.text}, {"state", stateJson()}});
}

web::HttpResponse StudioApi::postCommand(const json& body) {
  studio::Studio& s = *studio_;
  const std::string line = text(body, "line", "command");
  if (line.size() > 2000) throw BadRequest("command: a line of at most 2000 characters");
  // compute, vet and export run aside as their buttons' requests do.
  const auto parsed = studio::parseCommand(line);
  if (const Cmd* c = std::get_if<Cmd>(&parsed); c && studio::CommandWindow::isLong(*c))
    return aside(
        *c,
        [](Job& j) {
          if (j.reply.report) j.out["report"] = json::parse(reportJson(*j.reply.report));
          if (j.reply.path) {
            const Motion motion(j.cell, j.program, *j.reply.path);
            j.out["scene"] = motionScene(j.cell, j.program, motion, nullptr, nullptr);
          } else if (j.reply.trace) {
            j.out["scene"] = motionScene(j.cell, j.program, j.reply.trace->motion, &*j.reply.report,
                                         &j.reply.trace->curve);
          }
        },
        [this](Job& j) {
          j.out["ok"] = j.reply.ok;
          j.out["output"] = j.reply.text;
          j.out["state"] = stateJson();
          j.out["program"] = programJson();
          return answer(200, j.out);
        });
  const studio::Reply r = window_.run(line);
  push();
  json out = {{"ok", r.ok}, {"output", r.text}, {"state", stateJson()}, {"program", programJson()}};
  if (r.report) out["report"] = json::parse(reportJson(*r.report));
  // A path computed or vetted from the window plays in the view as the buttons' do.
  if (r.path) {
    const Motion motion(s.cell(), s.program(), *r.path);
    out["scene"] = sceneJson(&motion, nullptr, nullptr);
  } else if (r.trace) {
    out["scene"] = sceneJson(&r.trace->motion, &*r.report, &r.trace->curve);
  }
  return answer(200, out);
}

web::HttpResponse StudioApi::postObject(const json& body) {
  const std::string w = "object";
  const std::string name = text(body, "name", w);
  Cmd c;
  c.name = name;
  if (body.contains("pose")) {
    if (!body["pose"].is_array() || body["pose"].size() != 6)
      throw BadRequest("object: \"pose\" must be six numbers x y z rz ry rx");
    c.op = Op::ObjectPose;
    for (const json& v : body["pose"]) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw BadRequest("object: \"pose\" must be six finite numbers");
      c.values.push_back(v.get<double>());
    }
  } else if (body.contains("fixed")) {
    c.op = Op::ObjectFixed;
    c.flag = flag(body, "fixed", w);
  } else if (body.contains("rename")) {
    c.op = Op::ObjectName;
    c.text = text(body, "rename", w);
  } else if (body.contains("reset")) {
    c.op = Op::Reset;
  } else {
    throw BadRequest("object: expected \"pose\", \"fixed\", \"rename\" or \"reset\"");
  }
  return act(c, false);
}

web::HttpResponse StudioApi::postUndo(const json& /*body*/) {
  Cmd c;
  c.op = Op::Undo;
  return act(c, true);
}

web::HttpResponse StudioApi::postRedo(const json& /*body*/) {
  Cmd c;
  c.op = Op::Redo;
  return act(c, true);
}

// The command window's language as the page shows it (help, completion): the same table
// the parser and `help` are made of.
web::HttpResponse StudioApi::getCommands(const json& /*body*/) {
  json out = json::array();
  for (const studio::CommandSpec& c : studio::commandTable())
    out.push_back({{"names", c.names}, {"usage", c.usage}, {"help", c.help}});
  return answer(200, {{"commands", out}});
}

}  // namespace olp::cli
