// The studio's server over a real socket on 127.0.0.1 (port 0): the token on every request,
// bad requests answered 400 without a change, refusals 409, a flood of malformed requests
// survived, and every change pushed to every open websocket.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <future>
#include <thread>

#include <fmt/format.h>

#include "engine/core/text.hpp"
#include "engine/io/olp_file.hpp"
#include "geometry/temp_dir.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/movemaster/run.hpp"
#include "robots/robots.hpp"
#include "tools/studio/api.hpp"
#include "tools/studio/web_server.hpp"

namespace olp::cli {
namespace {

using nlohmann::json;

int connectTo(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval tv{30, 0};  // a vet of the pick-and-place on a busy machine
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

void sendAll(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::send(fd, s.data() + done, s.size() - done, MSG_NOSIGNAL);
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

struct Answer {
  int status = 0;
  std::string body;
};

// One request on its own connection; the server closes it after answering.
Answer request(std::uint16_t port, const std::string& method, const std::string& target,
               const std::string& body = "", const std::string& token = "secret") {
  const int fd = connectTo(port);
  if (fd < 0) return {};
  std::string req = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  if (!token.empty()) req += "X-Olp-Token: " + token + "\r\n";
  req += "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  sendAll(fd, req);
  std::string got;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<size_t>(n));
    const size_t head = got.find("\r\n\r\n");
    if (head == std::string::npos) continue;
    const size_t cl = got.find("Content-Length: ");
    if (cl != std::string::npos && cl < head) {
      const size_t len = std::stoul(got.substr(cl + 16));
      if (got.size() >= head + 4 + len) break;
    }
  }
  ::close(fd);
  Answer a;
  if (got.size() > 12) a.status = std::atoi(got.c_str() + 9);
  const size_t head = got.find("\r\n\r\n");
  if (head != std::string::npos) a.body = got.substr(head + 4);
  return a;
}

// Bytes sent as they are on a connection of their own; everything the server answers until it
// closes the connection.
std::string raw(std::uint16_t port, const std::string& bytes) {
  const int fd = connectTo(port);
  if (fd < 0) return "";
  sendAll(fd, bytes);
  std::string got;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return got;
}

int statusOf(const std::string& answer) { return answer.size() > 12 ? std::atoi(answer.c_str() + 9) : 0; }

std::string bodyOf(const std::string& answer) {
  const size_t head = answer.find("\r\n\r\n");
  return head == std::string::npos ? "" : answer.substr(head + 4);
}

// A request with the headers given (Host among them, or not).
std::string withHeaders(const std::string& method, const std::string& target, const std::string& headers,
                        const std::string& body = "") {
  return method + " " + target + " HTTP/1.1\r\n" + headers + "Content-Length: " + std::to_string(body.size()) +
         "\r\n\r\n" + body;
}

// A websocket client just good enough to read what the server pushes.
struct Socket {
  int fd = -1;
  bool open(std::uint16_t port, const std::string& token, const std::string& headers = "") {
    fd = connectTo(port);
    sendAll(fd, "GET /ws?token=" + token +
                    " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
                    headers + "\r\n");
    std::string got;
    char c;
    while (got.find("\r\n\r\n") == std::string::npos && ::recv(fd, &c, 1, 0) == 1) got += c;
    return got.rfind("HTTP/1.1 101", 0) == 0;
  }
  bool readExactly(unsigned char* p, size_t n) {
    size_t done = 0;
    while (done < n) {
      const ssize_t k = ::recv(fd, p + done, n - done, 0);
      if (k <= 0) return false;
      done += static_cast<size_t>(k);
    }
    return true;
  }
  std::string message() {
    unsigned char h[2];
    if (!readExactly(h, 2)) return "";
    uint64_t len = h[1] & 0x7f;
    if (len == 126) {
      unsigned char e[2];
      readExactly(e, 2);
      len = (uint64_t(e[0]) << 8) | e[1];
    } else if (len == 127) {
      unsigned char e[8];
      readExactly(e, 8);
      len = 0;
      for (unsigned char b : e) len = (len << 8) | b;
    }
    std::string s(len, '\0');
    readExactly(reinterpret_cast<unsigned char*>(s.data()), len);
    return s;
  }
  ~Socket() {
    if (fd >= 0) ::close(fd);
  }
};

class Server : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/pick-place/";
    Cell cell = loadCell(dir + "pick-place.olp", [](const std::string& m, const std::string& d) {
      return robots::loadModel(m, {std::filesystem::path(d)});
    });
    start(std::make_unique<studio::Studio>(std::move(cell), loadProgram(dir + "pick-place.pts")));
  }
  // Serves `s` on a free port of 127.0.0.1, token "secret".
  void start(std::unique_ptr<studio::Studio> s) {
    studio_ = std::move(s);
    api_ = std::make_unique<StudioApi>(*studio_, "secret", [this](const std::string& m, web::Message kind) {
      if (server_) server_->broadcast(m, kind);
    });
    web::ServerHandlers h;
    h.http = [this](const web::HttpRequest& r) { return api_->handle(r); };
    h.accept_socket = [this](const web::HttpRequest& r) { return api_->acceptSocket(r); };
    h.greeting = [this]() { return api_->snapshot(); };
    server_ = std::make_unique<web::WebServer>(h, StudioApi::kMaxBody);
    port_ = server_->listen("127.0.0.1", 0);
    thread_ = std::thread([this]() { server_->run(false); });
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
  }
  std::unique_ptr<studio::Studio> studio_;
  std::unique_ptr<StudioApi> api_;
  std::unique_ptr<web::WebServer> server_;
  std::thread thread_;
  std::uint16_t port_ = 0;
};

TEST_F(Server, EveryRequestNeedsTheToken) {
  EXPECT_NE(port_, 0);
  EXPECT_EQ(request(port_, "GET", "/api/state", "", "").status, 403);
  EXPECT_EQ(request(port_, "GET", "/api/state", "", "wrong").status, 403);
  EXPECT_EQ(request(port_, "POST", "/api/jog", R"({"axis":"z","delta":5})", "secrex").status, 403);
  // The token comes in the header: never in a request's URL, which logs and histories keep.
  EXPECT_EQ(request(port_, "GET", "/api/state?token=secret", "", "").status, 403);
  EXPECT_EQ(request(port_, "POST", "/api/jog?token=secret", R"({"axis":"z","delta":5})", "").status, 403);
  const Answer a = request(port_, "GET", "/api/state");
  ASSERT_EQ(a.status, 200);
  const json s = json::parse(a.body);
  EXPECT_EQ(s["point"], 1);
  EXPECT_EQ(s["joints"].size(), 5u);
  // The page itself carries no secret and is served to anyone who asks for it.
  EXPECT_EQ(request(port_, "GET", "/", "", "").status, 200);
  Socket ws;
  EXPECT_FALSE(ws.open(port_, "wrong"));
}

TEST_F(Server, BadRequestsAre400AndChangeNothing) {
  const std::string before = request(port_, "GET", "/api/state").body;
  const std::string program = request(port_, "GET", "/api/program").body;
  struct Case {
    std::string target, body, error;
  };
  const std::vector<Case> cases = {
      {"/api/jog", "{bad", "malformed JSON"},
      {"/api/jog", "[1,2]", "expected a JSON object"},
      {"/api/jog", R"({"axis":"z"})", "jog: expected \"delta\" (a number)"},
      {"/api/jog", R"({"axis":"w","delta":1})", "jog: \"axis\" must be x, y, z, pitch, roll or j1..j6, got 'w'"},
      {"/api/jog", R"({"axis":"z","delta":"5"})", "jog: \"delta\" must be a number"},
      {"/api/jog", R"({"axis":"z","delta":NaN})", "malformed JSON"},
      {"/api/jog", R"({"axis":"z","delta":1e999})", "malformed JSON"},
      {"/api/joints", R"({"joints":[1,2,3]})", "joints: expected 5 values, got 3"},
      {"/api/joints", R"({"joints":[0,30,-90,50,"x"]})", "joints: every value must be a finite number"},
      {"/api/goto", R"({"controller":{"x":1,"y":2,"z":3,"pitch":4}})", "goto: expected \"roll\" (a number)"},
      {"/api/points", R"({"action":"fly"})", "points: \"action\" must be"},
      {"/api/points", R"({"action":"add","speed":12})", "points: \"speed\" must be a level 0..9"},
      {"/api/points", R"({"action":"add","hold":"block_a"})", "points: \"hold\" must be an array"},
      {"/api/command", R"({"line":5})", "command: expected \"line\" (a string)"},
      {"/api/export", R"({})", "export: expected \"dialect\" (a string)"},
  };
  for (const Case& c : cases) {
    const Answer a = request(port_, "POST", c.target, c.body);
    EXPECT_EQ(a.status, 400) << c.target << " " << c.body << ": " << a.body;
    const json e = json::parse(a.body, nullptr, false);
    ASSERT_TRUE(e.is_object()) << a.body;
    EXPECT_NE(e.value("error", std::string()).find(c.error), std::string::npos) << a.body;
  }
  EXPECT_EQ(request(port_, "GET", "/api/state").body, before);
  EXPECT_EQ(request(port_, "GET", "/api/program").body, program);
  EXPECT_EQ(request(port_, "POST", "/api/nothing", "{}").status, 404);
  // A body over the limit is refused unread.
  EXPECT_EQ(request(port_, "POST", "/api/command", std::string(StudioApi::kMaxBody + 10, ' ')).status, 413);
}

TEST_F(Server, RefusedMovesAre409WithTheReasonAndTheStateAsItWas) {
  const json before = json::parse(request(port_, "GET", "/api/state").body);
  const Answer a = request(port_, "POST", "/api/joints", R"({"joints":[0,200,-90,50,0]})");
  ASSERT_EQ(a.status, 409);
  const json e = json::parse(a.body);
  EXPECT_EQ(e["error"].get<std::string>().rfind("joint 2 (", 0), 0u) << a.body;
  EXPECT_EQ(e["state"]["joints"], before["joints"]);
  const Answer ok = request(port_, "POST", "/api/jog", R"({"frame":"world","axis":"z","delta":-10})");
  ASSERT_EQ(ok.status, 200) << ok.body;
  const json s = json::parse(ok.body);
  EXPECT_NEAR(s["controller"]["z"].get<double>(), before["controller"]["z"].get<double>() - 10, 1e-6);
  EXPECT_TRUE(s["clearance"]["distance"].is_number());
}

TEST_F(Server, SurvivesAFloodOfMalformedRequests) {
  const std::vector<std::string> junk = {"", "{", "}", "null", "[]", "\"x\"", "{\"axis\":", "\x01\x02\xff",
                                         R"({"joints":null})", R"({"controller":[1,2]})"};
  int answered = 0;
  for (int k = 0; k < 200; ++k) {
    const std::string& body = junk[static_cast<size_t>(k) % junk.size()];
    for (const char* target : {"/api/jog", "/api/joints", "/api/goto", "/api/points"}) {
      const Answer a = request(port_, "POST", target, body);
      if (a.status == 400) ++answered;
    }
  }
  EXPECT_EQ(answered, 800);
  // Garbage that is not HTTP at all.
  for (int k = 0; k < 20; ++k) {
    const int fd = connectTo(port_);
    sendAll(fd, "\x16\x03\x01 not http at all\r\n\r\n");
    ::close(fd);
  }
  EXPECT_EQ(request(port_, "GET", "/api/state").status, 200);
}

TEST_F(Server, EveryChangeReachesEveryOpenPage) {
  Socket a, b;
  ASSERT_TRUE(a.open(port_, "secret"));
  ASSERT_TRUE(b.open(port_, "secret"));
  EXPECT_EQ(json::parse(a.message())["type"], "snapshot");
  EXPECT_EQ(json::parse(b.message())["type"], "snapshot");
  ASSERT_EQ(request(port_, "POST", "/api/command", R"({"line":"j1 10"})").status, 200);
  for (Socket* s : {&a, &b}) {
    const json m = json::parse(s->message());
    EXPECT_NEAR(m["state"]["joints"][0].get<double>(), 10, 1e-9);
    EXPECT_EQ(m["log"].back()["line"], "j1 10");
  }
  ASSERT_EQ(request(port_, "POST", "/api/points", R"({"action":"add","speed":4})").status, 200);
  const json m = json::parse(a.message());
  EXPECT_EQ(m["program"]["points"].size(), 27u);
  EXPECT_EQ(m["program"]["points"][26]["speed"], 4);
  const json mb = json::parse(b.message());
  EXPECT_EQ(mb["program"]["points"].size(), 27u);
}

// A jog tells the pages the state and its log line, not the program; an edit of the program
// sends the whole snapshot.
TEST_F(Server, AJogPushesTheStateAloneAndAnEditTheSnapshot) {
  Socket ws;
  ASSERT_TRUE(ws.open(port_, "secret"));
  ASSERT_EQ(json::parse(ws.message())["type"], "snapshot");
  ASSERT_EQ(request(port_, "POST", "/api/jog", R"({"frame":"world","axis":"z","delta":-5})").status, 200);
  const json m = json::parse(ws.message());
  EXPECT_EQ(m["type"], "state");
  EXPECT_FALSE(m.contains("program"));
  ASSERT_EQ(m["log"].size(), 1u);
  EXPECT_EQ(m["log"][0]["line"], "jog world z -5");
  EXPECT_EQ(m["state"], json::parse(request(port_, "GET", "/api/state").body));
  // Refused, it still says so in the log.
  ASSERT_EQ(request(port_, "POST", "/api/joints", R"({"joints":[0,200,-90,50,0]})").status, 409);
  const json refused = json::parse(ws.message());
  EXPECT_EQ(refused["type"], "state");
  ASSERT_EQ(refused["log"].size(), 1u);
  EXPECT_FALSE(refused["log"][0]["ok"].get<bool>());
  ASSERT_EQ(request(port_, "POST", "/api/points", R"({"action":"add"})").status, 200);
  const json snap = json::parse(ws.message());
  EXPECT_EQ(snap["type"], "snapshot");
  EXPECT_EQ(snap["program"]["points"].size(), 27u);
  // A joints request (a slider's) that moves one joint, or the gripper alone, is logged as
  // that joint's or the gripper's command.
  const json st = json::parse(request(port_, "GET", "/api/state").body);
  json q = st["joints"];
  q[1] = 30.0;
  ASSERT_EQ(request(port_, "POST", "/api/joints", json{{"joints", q}, {"gripper", st["gripper"]}}.dump()).status, 200);
  EXPECT_EQ(json::parse(ws.message())["log"][0]["line"], "j2 30");
  ASSERT_EQ(request(port_, "POST", "/api/joints", json{{"joints", q}, {"gripper", 30}}.dump()).status, 200);
  EXPECT_EQ(json::parse(ws.message())["log"][0]["line"], "grip 30");
}

// The page's 3D view: the viewer bundle (no token: it is code, as the page is), the scene of
// the cell now, whose bodies are the state's, and the timelines of COMPUTE and VET.
TEST_F(Server, TheViewGetsTheSceneAndThePathsTimelines) {
  const Answer bundle = request(port_, "GET", "/viewer.js", "", "");
  ASSERT_EQ(bundle.status, 200);
  EXPECT_NE(bundle.body.find("OlpViewer"), std::string::npos);
  EXPECT_EQ(request(port_, "GET", "/api/scene", "", "").status, 403);
  const Answer sc = request(port_, "GET", "/api/scene");
  ASSERT_EQ(sc.status, 200);
  const json doc = json::parse(sc.body);
  EXPECT_EQ(doc["format"], "olp-scene");
  EXPECT_EQ(doc["timeline"]["duration"], 0.0);
  const json state = json::parse(request(port_, "GET", "/api/state").body);
  std::vector<std::string> drawn, posed;
  for (const json& b : doc["bodies"])
    if (b["kind"] != "floor") drawn.push_back(b["name"]);
  for (auto it = state["poses"].begin(); it != state["poses"].end(); ++it) posed.push_back(it.key());
  std::sort(drawn.begin(), drawn.end());
  std::sort(posed.begin(), posed.end());
  EXPECT_EQ(drawn, posed);

  const Answer path = request(port_, "POST", "/api/path", "{}");
  ASSERT_EQ(path.status, 200) << path.body;
  const json p = json::parse(path.body);
  EXPECT_DOUBLE_EQ(p["scene"]["timeline"]["duration"].get<double>(), p["path"]["cycle_time"].get<double>());
  EXPECT_EQ(p["scene"]["program"]["points"].size(), 26u);
  EXPECT_TRUE(p["scene"]["report"].is_null());

  const Answer vet = request(port_, "POST", "/api/vet", "{}");
  ASSERT_EQ(vet.status, 200) << vet.body;
  const json v = json::parse(vet.body);
  EXPECT_EQ(v["scene"]["report"]["verdict"], v["verdict"]);
  EXPECT_EQ(v["scene"]["report"]["findings"].size(), v["report"]["findings"].size());

  const Answer ws = request(port_, "GET", "/api/workspace");
  ASSERT_EQ(ws.status, 200);
  const json map = json::parse(ws.body);
  EXPECT_TRUE(map["valid"].get<bool>());
  EXPECT_FALSE(map["intervals"].empty());
}

// Saving from the page: a FIFO is refused at once (the server never waits on a reader), a NUL
// in a file name is a bad request, and two files are written both or neither.
TEST_F(Server, SavesAreRegularFilesBothOrNoneAndNamesHaveNoNul) {
  test::TempDir dir;
  const std::string fifo = (dir.path() / "pipe.pts").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const Answer f = request(port_, "POST", "/api/save", json{{"program", fifo}}.dump());
  EXPECT_EQ(f.status, 409) << f.body;
  EXPECT_EQ(json::parse(f.body)["error"],
            fmt::format("nothing written: {} is not a regular file (the studio writes only those)", fifo));
  const std::string nul = (dir.path() / "nul").string();
  const Answer n = request(port_, "POST", "/api/save", json{{"program", nul + std::string("\0tail.pts", 9)}}.dump());
  EXPECT_EQ(n.status, 400) << n.body;
  EXPECT_EQ(json::parse(n.body)["error"], "save: \"program\" holds a NUL character");
  EXPECT_FALSE(std::filesystem::exists(nul));
  const std::string pts = (dir.path() / "p.pts").string();
  const Answer both = request(port_, "POST", "/api/save",
                              json{{"program", pts}, {"cell", (dir.path() / "none" / "c.olp").string()}}.dump());
  EXPECT_EQ(both.status, 409) << both.body;
  EXPECT_FALSE(std::filesystem::exists(pts));
  const std::string olp = (dir.path() / "c.olp").string();
  const Answer ok = request(port_, "POST", "/api/save", json{{"program", pts}, {"cell", olp}}.dump());
  ASSERT_EQ(ok.status, 200) << ok.body;
  const json w = json::parse(ok.body);
  EXPECT_EQ(w["written"], json::array({pts, olp}));
  EXPECT_EQ(w["done"], "wrote " + pts + " and " + olp);
}

// The studio on a Movemaster program's run (docs/studio.md, "A Movemaster program"), over the
// API: the log says what was opened, the vet names the program's line as `olp vet` does, and
// neither a save nor an export writes over the program.
class ServerOnRobotCode : public Server {
 protected:
  void SetUp() override {
    Cell cell = loadCell(dir_ + "undefined-position.olp", [](const std::string& m, const std::string& d) {
      return robots::loadModel(m, {std::filesystem::path(d)});
    });
    Program run = movemaster::loadAndRun(mvm_, cell);
    start(std::make_unique<studio::Studio>(std::move(cell), std::move(run), mvm_));
  }
  const std::string dir_ = std::string(OLP_SOURCE_DIR) + "/scenes/movemaster/undefined-position/";
  const std::string mvm_ = dir_ + "undefined-position.mvm";
};

TEST_F(ServerOnRobotCode, VetsTheRunAndNeverWritesOverTheProgram) {
  const std::string before = readTextFile(mvm_);
  const json log = json::parse(request(port_, "GET", "/api/log").body)["log"];
  ASSERT_EQ(log.size(), 1u) << log;
  EXPECT_EQ(log[0]["line"], "open " + mvm_);
  const json program = json::parse(request(port_, "GET", "/api/program").body);
  EXPECT_EQ(program["path"], mvm_);
  EXPECT_EQ(program["points"].size(), 6u);  // `olp path`'s six points
  const Answer v = request(port_, "POST", "/api/vet", "{}");
  ASSERT_EQ(v.status, 200) << v.body;
  const json vet = json::parse(v.body);
  EXPECT_EQ(vet["verdict"], "fail");
  // `olp vet --json`'s finding on the scene.
  ASSERT_EQ(vet["report"]["findings"].size(), 1u) << vet["report"];
  const json f = vet["report"]["findings"][0];
  EXPECT_EQ(f["kind"], "controller_error");
  EXPECT_EQ(f["line"], 18);
  EXPECT_EQ(f["command"], "MO 5, C");
  EXPECT_EQ(f["message"], "the controller stops: position 5 is not defined");
  // An empty body saves the program to its file: refused, as is an export into it.
  const Answer save = request(port_, "POST", "/api/save", "{}");
  EXPECT_EQ(save.status, 409) << save.body;
  EXPECT_EQ(json::parse(save.body)["error"],
            "save: " + mvm_ + " is a Movemaster program; the studio saves points as a .pts and never "
            "writes over robot code: name another file, or export");
  const Answer ex = request(port_, "POST", "/api/export",
                            json{{"dialect", "movemaster"}, {"file", mvm_}, {"force", true}}.dump());
  EXPECT_EQ(ex.status, 409) << ex.body;
  EXPECT_EQ(json::parse(ex.body)["error"],
            "export: " + mvm_ + " is the Movemaster program the studio opened, which it never "
            "writes over: name another file");
  EXPECT_EQ(readTextFile(mvm_), before);
}

// Undo and redo over the API, with the program in the answer; the command table for the page.
TEST_F(Server, UndoRedoAndTheCommandTable) {
  const Answer none = request(port_, "POST", "/api/undo", "{}");
  EXPECT_EQ(none.status, 409);
  EXPECT_EQ(json::parse(none.body)["error"], "undo: nothing to undo");
  ASSERT_EQ(request(port_, "POST", "/api/points", json{{"action", "set"}, {"index", 0}, {"speed", 2}}.dump()).status, 200);
  ASSERT_EQ(request(port_, "POST", "/api/points", json{{"action", "set"}, {"index", 9}, {"move", "L"}, {"k", 7}}.dump()).status, 200);
  const Answer undo = request(port_, "POST", "/api/undo", "{}");
  ASSERT_EQ(undo.status, 200) << undo.body;
  EXPECT_EQ(json::parse(undo.body)["program"]["points"][9]["interp"], "J");
  EXPECT_EQ(json::parse(undo.body)["program"]["points"][0]["speed"], 2);
  ASSERT_EQ(request(port_, "POST", "/api/undo", "{}").status, 200);
  EXPECT_EQ(studio_->program().points[0].speed, 7);
  const Answer redo = request(port_, "POST", "/api/redo", "{}");
  ASSERT_EQ(redo.status, 200);
  EXPECT_EQ(json::parse(redo.body)["program"]["points"][0]["speed"], 2);
  const json p = json::parse(request(port_, "GET", "/api/program").body)["points"][9];
  EXPECT_EQ(p["line_steps"], 0);
  // Each point's controller coordinates, as the controller reads its joints.
  const RobotModel& m = studio_->robot().model;
  JointVector q(m.dof());
  for (int j = 0; j < m.dof(); ++j) q[j] = studio_->program().points[9].joints[static_cast<size_t>(j)];
  const auto c = robots::controllerPosition(m, q, studio_->robot().X_WT);
  EXPECT_DOUBLE_EQ(p["controller"]["x"].get<double>(), c.x);
  EXPECT_DOUBLE_EQ(p["controller"]["z"].get<double>(), c.z);
  EXPECT_DOUBLE_EQ(p["controller"]["pitch"].get<double>(), c.pitch);
  const Answer k = request(port_, "POST", "/api/points", json{{"action", "set"}, {"index", 9}, {"move", "L"}, {"k", 1.5}}.dump());
  EXPECT_EQ(k.status, 400);
  EXPECT_EQ(json::parse(k.body)["error"], "points: \"k\" must be a whole number 0..255");
  const json table = json::parse(request(port_, "GET", "/api/commands").body)["commands"];
  ASSERT_EQ(table.size(), studio::commandTable().size());
  EXPECT_EQ(table[0]["usage"], "j1 .. j5 VALUE");
}

// EXPORT into a file and the report's page from VET, regular files only.
TEST_F(Server, ExportAndTheReportGoToFiles) {
  test::TempDir dir;
  const std::string out = (dir.path() / "pick.mvm").string();
  const Answer e = request(port_, "POST", "/api/export", json{{"dialect", "movemaster"}, {"file", out}}.dump());
  ASSERT_EQ(e.status, 200) << e.body;
  EXPECT_EQ(json::parse(e.body)["written"], json::array({out}));
  EXPECT_EQ(readTextFile(out), json::parse(e.body)["code"].get<std::string>());
  const std::string fifo = (dir.path() / "pipe.mvm").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const Answer f = request(port_, "POST", "/api/export", json{{"dialect", "movemaster"}, {"file", fifo}}.dump());
  EXPECT_EQ(f.status, 409);
  EXPECT_EQ(json::parse(f.body)["error"],
            fmt::format("nothing written: {} is not a regular file (the studio writes only those)", fifo));
  const Answer empty = request(port_, "POST", "/api/export", json{{"dialect", "movemaster"}, {"file", ""}}.dump());
  EXPECT_EQ(empty.status, 400);
  EXPECT_EQ(json::parse(empty.body)["error"], "export: \"file\" must name a file");
  const std::string html = (dir.path() / "report.html").string();
  const Answer v = request(port_, "POST", "/api/vet", json{{"html", html}}.dump());
  ASSERT_EQ(v.status, 200) << v.body;
  EXPECT_EQ(json::parse(v.body)["written"], json::array({html}));
  const std::string page = readTextFile(html);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u) << page.substr(0, 40);
  EXPECT_NE(page.find("olpScene"), std::string::npos);
  // The report's text, for the findings panel.
  EXPECT_EQ(json::parse(v.body)["text"].get<std::string>().rfind("cell: ", 0), 0u);
}

// The object names and poses the API takes are those the .olp reader takes.
TEST_F(Server, ObjectNamesAndPosesAreTheReadersOwn) {
  for (const char* bad : {"floor", "a.b", "a*b", "#x", "<b>x</b>"}) {
    const Answer a = request(port_, "POST", "/api/object", json{{"name", "block_a"}, {"rename", bad}}.dump());
    EXPECT_EQ(a.status, 409) << bad << ": " << a.body;
  }
  const Answer p = request(port_, "POST", "/api/object", R"({"name":"block_a","pose":[1e300,0,0,0,0,0]})");
  EXPECT_EQ(p.status, 409) << p.body;
  EXPECT_EQ(json::parse(p.body)["error"], "pose: x, y and z must be within -1e6..1e6 mm, got 1e+300 0 0");
  EXPECT_FALSE(json::parse(request(port_, "GET", "/api/state").body)["cell_dirty"].get<bool>());
}

// Text that is not UTF-8 is a bad request that says where; a file name that is not UTF-8 is
// written with U+FFFD, and every answer still says what was done.
TEST_F(Server, NonUtf8IsABadRequestAndNamesNeverSpoilAnAnswer) {
  const Answer a = request(port_, "POST", "/api/command", "{\"line\":\"j1 \xff\"}");
  EXPECT_EQ(a.status, 400) << a.body;
  EXPECT_EQ(json::parse(a.body)["error"], "the request's body is not UTF-8: byte 0xFF at offset 12");
  const Answer t = request(port_, "GET", "/api/st\xc3\x28te");
  EXPECT_EQ(t.status, 400) << t.body;
  EXPECT_EQ(json::parse(t.body)["error"], "the request's target is not UTF-8: byte 0xC3 at offset 7");

  test::TempDir dir;
  const std::string latin1 = (dir.path() / "caf\xe9.olp").string();
  ASSERT_TRUE(studio_->saveCell(latin1));  // the cell's name is now no UTF-8
  const Answer j = request(port_, "POST", "/api/command", R"({"line":"j1 25"})");
  ASSERT_EQ(j.status, 200) << j.body;
  const json out = json::parse(j.body);
  EXPECT_TRUE(out["ok"].get<bool>());
  EXPECT_EQ(out["state"]["joints"][0], 25.0);
  EXPECT_EQ(out["program"]["cell"], (dir.path() / "caf\xef\xbf\xbd.olp").string());
  for (const char* get : {"/api/state", "/api/program", "/api/log", "/api/scene"})
    EXPECT_EQ(request(port_, "GET", get).status, 200) << get;
  Socket ws;
  ASSERT_TRUE(ws.open(port_, "secret"));
  EXPECT_EQ(json::parse(ws.message())["type"], "snapshot");
}

// Defence in depth against other sites' pages: a Host or an Origin that is not the studio's
// own is refused whatever the token, on HTTP and on the websocket.
TEST_F(Server, ForeignHostsAndOriginsAre403) {
  const std::string token = "X-Olp-Token: secret\r\n";
  EXPECT_EQ(statusOf(raw(port_, withHeaders("GET", "/api/state", token))), 400);  // no Host: not HTTP/1.1
  EXPECT_EQ(statusOf(raw(port_, withHeaders("GET", "/api/state", token + "Host: evil.example:80\r\n"))), 403);
  EXPECT_EQ(statusOf(raw(port_, withHeaders("GET", "/", "Host: 127.0.0.1.evil.example\r\n"))), 403);
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port_) + "\r\n";
  EXPECT_EQ(statusOf(raw(port_, withHeaders("GET", "/api/state", token + host + "Origin: http://evil.example\r\n"))),
            403);
  EXPECT_EQ(statusOf(raw(port_, withHeaders("GET", "/api/state", token + host + "Origin: null\r\n"))), 403);
  EXPECT_EQ(statusOf(raw(port_, withHeaders("GET", "/api/state",
                                            token + host + "Origin: http://127.0.0.1:" + std::to_string(port_) + "\r\n"))),
            200);
  for (const char* name : {"localhost", "LOCALHOST", "[::1]"})
    EXPECT_EQ(statusOf(raw(port_, withHeaders("GET", "/api/state",
                                              token + "Host: " + name + ":" + std::to_string(port_) + "\r\n"))),
              200)
        << name;
  Socket foreign;
  EXPECT_FALSE(foreign.open(port_, "secret", "Origin: http://evil.example\r\n"));
  Socket own;
  EXPECT_TRUE(own.open(port_, "secret", "Origin: http://127.0.0.1\r\n"));
}

// One request a connection, said so (Connection: close) so that a client sends what it
// pipelined again; a request with two Content-Length headers (or chunks) is refused.
TEST_F(Server, PipelinedRequestsAndTwoLengthsFollowHttp11) {
  const std::string head = "Host: 127.0.0.1\r\nX-Olp-Token: secret\r\n";
  const std::string two = withHeaders("GET", "/api/state", head) + withHeaders("GET", "/api/program", head);
  const std::string got = raw(port_, two);
  EXPECT_EQ(statusOf(got), 200);
  EXPECT_NE(got.find("Connection: close\r\n"), std::string::npos) << got.substr(0, 300);
  EXPECT_EQ(got.find("HTTP/1.1", 1), std::string::npos);  // the second is not answered
  const std::string body = R"({"line":"j1 5"})";
  const std::string dup = "POST /api/command HTTP/1.1\r\n" + head + "Content-Length: " + std::to_string(body.size()) +
                          "\r\nContent-Length: 3\r\n\r\n" + body;
  const std::string d = raw(port_, dup);
  EXPECT_EQ(statusOf(d), 400) << d;
  EXPECT_EQ(json::parse(bodyOf(d))["error"], "a request has one Content-Length");
  const std::string chunked = "POST /api/command HTTP/1.1\r\n" + head +
                              "Transfer-Encoding: chunked\r\n\r\nf\r\n" + body + "\r\n0\r\n\r\n";
  EXPECT_EQ(statusOf(raw(port_, chunked)), 400);
  EXPECT_EQ(json::parse(request(port_, "GET", "/api/state").body)["joints"][0], 0.0);
}

// The API takes the command line's ranges, and long work runs aside: while a vet runs, the
// state and jogs are answered, a second vet is told the studio is busy, and the vet answers
// after them.
TEST_F(Server, LongWorkRunsAsideAndTheRestIsAnswered) {
  const Answer huge = request(port_, "POST", "/api/vet", R"({"clearance":1e308})");
  EXPECT_EQ(huge.status, 400) << huge.body;
  EXPECT_EQ(json::parse(huge.body)["error"], "vet: \"clearance\": expected a value in 0..50 mm, got 1e+308");
  EXPECT_EQ(request(port_, "POST", "/api/vet", R"({"clearance":-1})").status, 400);
  const json typed = json::parse(request(port_, "POST", "/api/command", R"({"line":"vet 2000000"})").body);
  EXPECT_FALSE(typed["ok"].get<bool>());
  EXPECT_EQ(typed["output"], "clearance: expected a value in 0..50 mm, got 2e+06");

  // The vet runs aside: its answer is work for another thread; a second one meanwhile is
  // told the studio is busy, and jogs and the state are answered.
  web::HttpRequest vet;
  vet.method = "POST";
  vet.resource = "/api/vet";
  vet.headers = {{"Host", "127.0.0.1"}, {"X-Olp-Token", "secret"}};
  web::HttpResponse running = api_->handle(vet);
  ASSERT_TRUE(running.work && running.done) << running.status << " " << running.body;
  const web::HttpResponse busy = api_->handle(vet);
  EXPECT_EQ(busy.status, 503);
  EXPECT_EQ(json::parse(busy.body)["error"], "busy: 'vet' is still running; ask again when it has answered");
  running.work();
  const web::HttpResponse done = running.done();
  ASSERT_EQ(done.status, 200) << done.body;
  EXPECT_TRUE(json::parse(done.body)["report"].is_object());
  EXPECT_EQ(json::parse(request(port_, "GET", "/api/log").body)["log"].back()["line"], "vet");
  EXPECT_EQ(request(port_, "POST", "/api/vet", "{}").status, 200);  // no longer busy
}

// The server answers other requests while an answer's long work runs on its own thread.
TEST(WebServerWork, OtherRequestsAreAnsweredWhileLongWorkRuns) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<bool> finished{false};
  web::ServerHandlers h;
  h.http = [&](const web::HttpRequest& r) {
    web::HttpResponse res{200, "text/plain", "quick"};
    if (r.path() == "/long") {
      res.work = [released]() { released.wait(); };
      res.done = [&finished]() {
        finished = true;
        return web::HttpResponse{200, "text/plain", "long"};
      };
    }
    return res;
  };
  h.accept_socket = [](const web::HttpRequest&) { return false; };
  web::WebServer srv(h, 1024);
  const std::uint16_t port = srv.listen("127.0.0.1", 0);
  std::thread t([&]() { srv.run(false); });
  Answer slow;
  std::thread asker([&]() { slow = request(port, "GET", "/long"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const Answer quick = request(port, "GET", "/state");
  const bool before = !finished;
  release.set_value();
  asker.join();
  srv.stop();
  t.join();
  EXPECT_EQ(quick.status, 200);
  EXPECT_EQ(quick.body, "quick");
  EXPECT_TRUE(before) << "the quick request waited for the long one";
  EXPECT_EQ(slow.status, 200);
  EXPECT_EQ(slow.body, "long");
}

// A page that does not read: the server holds at most its queue for it (what it misses
// collapses into the latest message), and closes it when it stays behind; then nothing is
// held for it.
TEST(WebServerQueues, APageThatDoesNotReadIsBoundedGetsTheLatestAndIsClosed) {
  web::WebServer* server = nullptr;
  int sent = 0;
  web::ServerHandlers h;
  h.http = [&](const web::HttpRequest&) {
    server->broadcast(fmt::format("{:08d}", sent++) + std::string(64 * 1024, 'x'), web::Message::Update);
    return web::HttpResponse{200, "text/plain", "ok"};
  };
  h.accept_socket = [](const web::HttpRequest&) { return true; };
  h.greeting = []() { return std::string("hello"); };
  web::WebServer srv(h, 1024);
  server = &srv;
  srv.limitSockets(256 * 1024, 30);
  const std::uint16_t port = srv.listen("127.0.0.1", 0);
  std::thread t([&]() { srv.run(false); });
  constexpr int kBurst = 200;  // 13 MB, more than the kernel's buffers hold
  {
    Socket slow;
    ASSERT_TRUE(slow.open(port, "any"));
    ASSERT_EQ(slow.message(), "hello");
    for (int k = 0; k < kBurst; ++k) ASSERT_EQ(request(port, "GET", "/").status, 200);
    const auto [sockets, bytes] = srv.socketBacklog();
    EXPECT_EQ(sockets, 1u);
    EXPECT_LE(bytes, 512u * 1024) << "queued for a page that does not read";
    int got = 0;
    std::string last;
    while (last.substr(0, 8) != fmt::format("{:08d}", kBurst - 1)) {
      last = slow.message();
      ASSERT_FALSE(last.empty()) << "the latest message never came";
      ++got;
    }
    EXPECT_LT(got, kBurst) << "stale messages were all kept";
  }
  srv.limitSockets(256 * 1024, 0.2);
  Socket idle;
  ASSERT_TRUE(idle.open(port, "any"));
  for (int k = 0; k < kBurst; ++k) ASSERT_EQ(request(port, "GET", "/").status, 200);
  std::pair<std::size_t, std::size_t> backlog{1, 1};
  for (int k = 0; k < 100 && backlog.first > 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    backlog = srv.socketBacklog();
  }
  EXPECT_EQ(backlog.first, 0u) << "a page behind for seconds is still open";
  EXPECT_EQ(backlog.second, 0u);
  srv.stop();
  t.join();
}

}  // namespace
}  // namespace olp::cli
