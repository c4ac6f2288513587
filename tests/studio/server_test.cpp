// The studio's server over a real socket on 127.0.0.1 (port 0): the token on every request,
// bad requests answered 400 without a change, refusals 409, a flood of malformed requests
// survived, and every change pushed to every open websocket.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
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

// A websocket client just good enough to read what the server pushes.
struct Socket {
  int fd = -1;
  bool open(std::uint16_t port, const std::string& token) {
    fd = connectTo(port);
    sendAll(fd, "GET /ws?token=" + token +
                    " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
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
    studio_ = std::make_unique<studio::Studio>(std::move(cell), loadProgram(dir + "pick-place.pts"));
    api_ = std::make_unique<StudioApi>(*studio_, "secret", [this](const std::string& m) {
      if (server_) server_->broadcast(m);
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
  EXPECT_EQ(request(port_, "GET", "/api/state?token=secret", "", "").status, 200);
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

}  // namespace
}  // namespace olp::cli
