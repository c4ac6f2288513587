// olp studio: build, jog, teach, vet and export a program by hand in the browser.

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/stat.h>
#include <fcntl.h>
#include <iostream>
#include <memory>
#include <random>
#include <stdexcept>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/studio/studio.hpp"
#include "tools/common.hpp"
#include "tools/studio/api.hpp"
#include "tools/studio/web_server.hpp"

namespace olp::cli {

namespace {

std::string randomToken() {
  std::random_device rd;
  std::string t;
  for (int i = 0; i < 32; ++i) t += "0123456789abcdef"[rd() % 16];
  return t;
}

// A page only this user can read that sends the browser on to `url`: the token then stays
// off the command line of the browser's opener, which every user can read (as Jupyter does).
// Returns its path, or "" when it cannot be written.
std::string redirectFile(const std::string& url) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
  if (ec) return "";
  std::string name = (dir / "olp-studio-XXXXXX.html").string();
  const int fd = ::mkstemps(name.data(), 5);  // created 0600
  if (fd < 0) return "";
  const std::string html = fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">"
      "<meta http-equiv=\"refresh\" content=\"0;url={0}\"><title>olp studio</title></head>"
      "<body><p>Opening the studio: <a href=\"{0}\">{0}</a></p>"
      "<script>location.replace(\"{0}\");</script></body></html>\n",
      url);
  const bool ok = ::fchmod(fd, 0600) == 0 &&
                  ::write(fd, html.data(), html.size()) == static_cast<ssize_t>(html.size());
  if (::close(fd) != 0 || !ok) {
    ::unlink(name.c_str());
    return "";
  }
  return name;
}

// Opens `target` in the desktop's browser, detached; a failure only means the user opens it.
void openBrowser(const std::string& target) {
  const pid_t pid = fork();
  if (pid < 0) return;
  if (pid > 0) {
    waitpid(pid, nullptr, 0);
    return;
  }
  if (fork() != 0) _exit(0);  // the grandchild is not ours to wait for
  const int null = open("/dev/null", O_RDWR);
  if (null >= 0) {
    dup2(null, STDIN_FILENO);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
  }
  execlp("xdg-open", "xdg-open", target.c_str(), static_cast<char*>(nullptr));
  _exit(127);
}

}  // namespace

Command addStudio(CLI::App& parent) {
  struct Opts {
    std::string cell, program, host = "127.0.0.1", token;
    int port = 0;
    bool no_open = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "studio", "Teach a program by hand in the browser: jog the robot with live clearance, add "
                "points, compute, vet, export and save (a local server; Ctrl-C stops it). Nothing "
                "is written until you save");
  app->add_option("CELL", o->cell, "the workcell (.olp)")->required();
  app->add_option("PROGRAM", o->program, "the program to start from (.pts, or a Movemaster program: .mvm, .bas, opened as its "
                  "run); none: an empty one");
  app->add_option("--port", o->port, "the port to serve on (default 0: any free port)");
  app->add_option("--host", o->host,
                  "the address to serve on (default 127.0.0.1: this machine only)");
  app->add_option("--token", o->token,
                  "the token every request must carry (default: a fresh random one)");
  app->add_flag("--no-open", o->no_open, "do not open the page in a browser");
  return {app, [o]() {
            if (o->port < 0 || o->port > 65535)
              throw InputError(fmt::format("--port: expected 0..65535, got {}", o->port));
            if (!o->token.empty())
              for (unsigned char c : o->token)
                if (!std::isalnum(c) && c != '-' && c != '_' && c != '.')
                  throw InputError("--token: expected letters, digits, '-', '_' or '.'");
            const std::string token = o->token.empty() ? randomToken() : o->token;
            Cell cell = loadCellFile(o->cell);
            if (cell.robots.empty()) throw InputError(o->cell, 0, "the cell has no robot");
            // A Movemaster program is opened as its run, the points olp vet vets; a save
            // writes them as a .pts, never over the program (docs/studio.md).
            const bool robot_code = !o->program.empty() &&
                                    movemaster::isMovemasterFile(o->program, readTextFile(o->program));
            if (robot_code && !cell.devices.empty())
              throw InputError(o->program, 0,
                               "the studio does not run a Movemaster program in a cell with "
                               "devices yet (olp path, vet and export do)");
            Program prog = o->program.empty() ? Program{} : loadProgramFor(o->program, cell);
            studio::Studio studio(std::move(cell), std::move(prog),
                                  robot_code ? o->program : std::string());

            std::unique_ptr<web::WebServer> server;
            StudioApi api(studio, token, [&server](const std::string& m, web::Message kind) {
              if (server) server->broadcast(m, kind);
            });
            api.allowHost(o->host);
            web::ServerHandlers h;
            h.http = [&api](const web::HttpRequest& r) { return api.handle(r); };
            h.accept_socket = [&api](const web::HttpRequest& r) { return api.acceptSocket(r); };
            h.greeting = [&api]() { return api.snapshot(); };
            server = std::make_unique<web::WebServer>(h, StudioApi::kMaxBody);
            std::uint16_t port = 0;
            try {
              port = server->listen(o->host, static_cast<std::uint16_t>(o->port));
            } catch (const std::runtime_error& e) {
              throw InputError(e.what());
            }
            const std::string host = o->host.find(':') != std::string::npos ? "[" + o->host + "]" : o->host;
            const std::string url = fmt::format("http://{}:{}/?token={}", host, port, token);
            fmt::print("olp studio: {} at {}\n", o->cell, url);
            if (robot_code)
              fmt::print("olp studio: {} is a Movemaster program, opened as its run ({} points); "
                         "a save writes them as a .pts, never over it\n",
                         o->program, studio.program().points.size());
            fmt::print("Ctrl-C stops it.\n");
            std::fflush(stdout);
            // The browser is given a local file that redirects, never the token itself.
            const std::string redirect = o->no_open ? std::string() : redirectFile(url);
            if (!redirect.empty()) openBrowser(redirect);
            server->run(true);
            if (!redirect.empty()) ::unlink(redirect.c_str());
            fmt::print("olp studio: stopped{}\n",
                       studio.dirty() ? " (unsaved changes were not written)" : "");
            return kOk;
          }};
}

}  // namespace olp::cli
