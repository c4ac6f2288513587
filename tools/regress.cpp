// olp regress: vets every scene under the given folders and compares each outcome with the
// scene's expect.json (a scene: a folder with one .olp, one program (.pts, .mvm or .bas) and an
// expect.json). Each scene is vetted in a process of its own (this program, run again on that
// one scene), so that a scene that aborts or hangs is that scene's failure and the others still
// run.

#include <fmt/format.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <condition_variable>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/report/expect.hpp"
#include "tools/common.hpp"

namespace olp::cli {

namespace fs = std::filesystem;

namespace {

struct Scene {
  std::string dir;  ///< as the user named it: "scenes/pallet"
  std::string cell, program, expect;
  std::string problem;  ///< why a folder that looks like a scene is not one ("" if it is)
};

struct Outcome {
  bool done = false;
  bool passed = false;
  bool loaded = false;  ///< the cell and program loaded and were vetted
  std::string verdict;
  size_t findings = 0;
  double elapsed_ms = 0;
  double wall_s = 0;
  std::vector<std::string> differences;  ///< or the error that stopped the scene
  std::optional<nlohmann::json> expectation;  ///< what was found, for --update (when loaded)
};

// What is wrong with `p`, an entry of a scene folder, as a file to read ("" if nothing is).
std::string fileProblem(const fs::path& p) {
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    return fmt::format("{}: cannot be read ({})", p.generic_string(), ec.message());
  if (!fs::exists(st)) return fmt::format("{}: a dangling symbolic link", p.generic_string());
  if (!fs::is_regular_file(st)) return fmt::format("{}: not a regular file", p.generic_string());
  return {};
}

std::string listed(const std::vector<fs::path>& files) {
  std::string out;
  for (const fs::path& f : files) out += (out.empty() ? "" : ", ") + f.filename().string();
  return out;
}

// The scene in `dir`, if the folder looks like one: it holds a .olp, a program (.pts, .mvm, .bas) or an expect.json
// (of any kind: a link that dangles or loops counts). A scene is exactly one of each, each a
// regular file; a folder that looks like a scene and is not one comes back with its problem.
std::optional<Scene> sceneIn(const fs::path& dir) {
  std::vector<fs::path> olp, pts, expect;
  std::error_code ec;
  for (fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() == ".olp") olp.push_back(p);
    if (p.extension() == ".pts" || movemaster::hasMovemasterExtension(p)) pts.push_back(p);
    if (p.filename() == "expect.json") expect.push_back(p);
  }
  if (olp.empty() && pts.empty() && expect.empty()) return std::nullopt;
  std::sort(olp.begin(), olp.end());
  std::sort(pts.begin(), pts.end());
  const fs::path d = dir.lexically_normal();
  std::string name = d.generic_string();
  while (name.size() > 1 && name.back() == '/') name.pop_back();
  Scene s{name, olp.empty() ? "" : olp[0].generic_string(),
          pts.empty() ? "" : pts[0].generic_string(), (dir / "expect.json").generic_string(), ""};
  std::vector<std::string> problems;
  if (olp.empty()) problems.push_back("no cell (.olp file)");
  if (olp.size() > 1) problems.push_back(fmt::format("{} cells ({}), expected one", olp.size(), listed(olp)));
  if (pts.empty()) problems.push_back("no program (.pts file)");
  if (pts.size() > 1)
    problems.push_back(fmt::format("{} programs ({}), expected one", pts.size(), listed(pts)));
  if (expect.empty()) problems.push_back("no expect.json");
  for (const auto* files : {&olp, &pts, &expect})
    if (files->size() == 1)
      if (std::string why = fileProblem(files->front()); !why.empty()) problems.push_back(why);
  for (const std::string& p : problems) s.problem += (s.problem.empty() ? "" : "; ") + p;
  return s;
}

std::vector<Scene> findScenes(const std::vector<std::string>& dirs) {
  std::vector<Scene> scenes;
  for (const std::string& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) throw InputError(fmt::format("{}: not a folder", d));
    std::vector<Scene> found;
    if (auto s = sceneIn(d)) found.push_back(*s);
    for (fs::recursive_directory_iterator
             it(d, fs::directory_options::skip_permission_denied, ec), end;
         !ec && it != end; it.increment(ec)) {
      std::error_code e2;
      if (it->is_directory(e2) && !it->is_symlink(e2))
        if (auto s = sceneIn(it->path())) found.push_back(*s);
    }
    std::sort(found.begin(), found.end(),
              [](const Scene& a, const Scene& b) { return a.dir < b.dir; });
    scenes.insert(scenes.end(), found.begin(), found.end());
  }
  if (scenes.empty()) throw InputError("no scenes found (a folder with one .olp, one program (.pts, .mvm or .bas) and an expect.json)");
  return scenes;
}

// A scene whose expect.json holds "runs" is a Movemaster program vetted with --branches all
// (docs/movemaster.md): {"verdict": the worst, "runs": [{"outcomes": [...], "verdict",
// "findings", "grasps"}, ...]}, one entry per run in the order runBranches makes them, each
// outcome naming the program by its file name.
bool hasRuns(const std::string& expect_path) {
  try {
    const nlohmann::json j = nlohmann::json::parse(readTextFile(expect_path));
    return j.is_object() && j.contains("runs");
  } catch (const nlohmann::json::exception&) {
    return false;  // loadExpectation says what is wrong with it
  }
}

void runBranchesHere(const Scene& s, const Cell& cell, Outcome& o) {
  const nlohmann::json expect = nlohmann::json::parse(readTextFile(s.expect));
  auto bad = [&](const std::string& what) { throw InputError(s.expect, 0, what); };
  for (const auto& [k, v] : expect.items())
    if (k != "verdict" && k != "runs")
      bad(fmt::format("unexpected key \"{}\" beside \"runs\" (expected \"verdict\", \"runs\")",
                      k));
  if (!expect.contains("verdict") || !expect["verdict"].is_string())
    bad("expected \"verdict\": \"pass\", \"warn\" or \"fail\"");
  if (!expect["runs"].is_array() || expect["runs"].empty())
    bad("expected \"runs\": an array of runs, each {\"outcomes\": [...], \"verdict\", ...}");
  constexpr int kMaxSceneBranches = 64;
  const movemaster::Branches b = loadBranchesFor(s.program, cell, {}, kMaxSceneBranches);
  const std::string file = fs::path(s.program).filename().string();
  VetOptions vo;
  vo.jobs = 1;  // the scenes run in parallel, each on one thread
  nlohmann::json found = {{"verdict", "pass"}, {"runs", nlohmann::json::array()}};
  const nlohmann::json& want_runs = expect["runs"];
  if (want_runs.size() != b.runs.size())
    o.differences.push_back(
        fmt::format("expected {} runs, got {}", want_runs.size(), b.runs.size()));
  if (b.left)
    o.differences.push_back(fmt::format("{} outcomes not run: past {} runs", b.left,
                                        kMaxSceneBranches));
  for (size_t k = 0; k < b.runs.size(); ++k) {
    const Report report = runVet(cell, b.runs[k].trace, s.cell, s.program, vo).report;
    std::vector<std::string> outcomes;
    for (const std::string& out : b.runs[k].outcomes)
      outcomes.push_back(out.starts_with(s.program + ":") ? file + out.substr(s.program.size())
                                                          : out);
    o.findings += report.findings.size();
    o.elapsed_ms += report.elapsed_ms;
    nlohmann::json run = expectationFromReport(report);
    run["outcomes"] = outcomes;
    found["runs"].push_back(run);
    found["verdict"] = worseVerdict(found["verdict"].get<std::string>(), report.verdict());
    if (k >= want_runs.size()) continue;
    nlohmann::json want = want_runs[k];
    if (!want.is_object() || !want.contains("outcomes") || !want["outcomes"].is_array())
      bad(fmt::format("runs[{}]: expected an object with \"outcomes\": [...]", k));
    const nlohmann::json want_outcomes = want["outcomes"];
    want.erase("outcomes");
    if (want_outcomes != nlohmann::json(outcomes))
      o.differences.push_back(fmt::format("run {}: expected the outcomes {}, got {}", k + 1,
                                          want_outcomes.dump(), nlohmann::json(outcomes).dump()));
    for (const std::string& d :
         compareExpectation(report, want, fmt::format("{} (runs[{}])", s.expect, k)))
      o.differences.push_back(fmt::format("run {}: {}", k + 1, d));
  }
  o.loaded = true;
  o.verdict = found["verdict"].get<std::string>();
  if (o.verdict != expect["verdict"].get<std::string>())
    o.differences.insert(o.differences.begin(),
                         fmt::format("expected the verdict {}, got {}",
                                     expect["verdict"].get<std::string>(), o.verdict));
  o.passed = o.differences.empty();
  if (!o.passed) o.expectation = found;
}

// Vets the scene here, in this process (the child's side).
Outcome runSceneHere(const Scene& s) {
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Cell cell = loadCellFile(s.cell);
    if (hasRuns(s.expect)) {
      runBranchesHere(s, cell, o);
      o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return o;
    }
    std::optional<DeviceRun> devices;
    const Program prog = loadProgramFor(s.program, cell, {}, &devices);
    VetOptions vo;
    vo.jobs = 1;  // the scenes run in parallel, each on one thread
    Report report = runVet(devices ? devices->world.cell : cell, prog, s.cell, s.program, vo,
                           devices ? &devices->world.devices : nullptr)
                        .report;
    if (devices) addDeviceRun(report, *devices);
    o.loaded = true;
    o.verdict = report.verdict();
    o.findings = report.findings.size();
    o.elapsed_ms = report.elapsed_ms;
    o.differences = compareExpectation(report, loadExpectation(s.expect), s.expect);
    o.passed = o.differences.empty();
    if (!o.passed) o.expectation = expectationFromReport(report);
  } catch (const InputError& e) {
    o.differences = {e.what()};
  } catch (const std::exception& e) {
    o.differences = {fmt::format("internal error: {}", e.what())};
  }
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

// A test hook (docs/testing.md): with OLP_TEST_FAULT_FILE set, a scene whose folder holds a file
// of that name reading "abort" or "hang" does so in its child, as a scene that crashes the
// engine or never ends would. Without the variable such a file means nothing.
void testFault(const Scene& s) {
  const char* name = std::getenv("OLP_TEST_FAULT_FILE");
  if (name == nullptr || *name == 0) return;
  std::error_code ec;
  const fs::path f = fs::path(s.dir) / name;
  if (!fs::is_regular_file(f, ec)) return;
  std::string what = readTextFile(f);
  while (!what.empty() && std::isspace(static_cast<unsigned char>(what.back()))) what.pop_back();
  if (what == "abort") std::abort();
  if (what == "hang")
    for (;;) ::pause();
}

nlohmann::json outcomeJson(const Outcome& o) {
  nlohmann::json j = {{"loaded", o.loaded},     {"passed", o.passed},
                      {"verdict", o.verdict},   {"findings", o.findings},
                      {"elapsed_ms", o.elapsed_ms}, {"differences", o.differences}};
  if (o.expectation) j["expectation"] = *o.expectation;
  return j;
}

Outcome outcomeFrom(const nlohmann::json& j) {
  Outcome o;
  o.loaded = j.at("loaded").get<bool>();
  o.passed = j.at("passed").get<bool>();
  o.verdict = j.at("verdict").get<std::string>();
  o.findings = j.at("findings").get<size_t>();
  o.elapsed_ms = j.at("elapsed_ms").get<double>();
  o.differences = j.at("differences").get<std::vector<std::string>>();
  if (j.contains("expectation")) o.expectation = j.at("expectation");
  return o;
}

// What a child left on standard error, as one line: its last non-empty line, clipped.
std::string lastLine(const std::string& text) {
  size_t end = text.size();
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r')) --end;
  const size_t start = text.rfind('\n', end == 0 ? 0 : end - 1);
  return clipped(text.substr(start == std::string::npos ? 0 : start + 1,
                             end - (start == std::string::npos ? 0 : start + 1)));
}

struct ChildRun {
  int status = 0;           ///< waitpid's status
  bool timed_out = false;
  std::string out, err;     ///< what it wrote (the end of standard error only)
};

// Runs this program with `args` and waits for it, at most `timeout_s`; killed beyond.
ChildRun runChild(const std::vector<std::string>& args, double timeout_s) {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]), ::close(out_pipe[1]);
    throw std::runtime_error("pipe failed");
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) {
    ::close(out_pipe[0]), ::close(err_pipe[0]);
    throw std::runtime_error(fmt::format("cannot run the scene's process ({})", std::strerror(rc)));
  }
  ChildRun r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[1 << 16];
  while (open_fds > 0) {
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      r.timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    const int n = ::poll(fds, 2, static_cast<int>(std::min(left * 1000 + 1, 60000.0)));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    for (pollfd& p : fds) {
      if (p.fd < 0 || p.revents == 0) continue;
      const ssize_t k = ::read(p.fd, buf, sizeof buf);
      if (k <= 0) {
        ::close(p.fd);
        p.fd = -1;
        --open_fds;
        continue;
      }
      std::string& into = p.fd == out_pipe[0] ? r.out : r.err;
      into.append(buf, static_cast<size_t>(k));
      // Keep the end of standard error, and no more of standard output than a report's worth.
      if (&into == &r.err && into.size() > (1u << 16)) into.erase(0, into.size() - (1u << 15));
      if (&into == &r.out && into.size() > (64u << 20)) {
        ::kill(pid, SIGKILL);
        into.clear();
      }
    }
  }
  for (pollfd& p : fds)
    if (p.fd >= 0) ::close(p.fd);
  while (::waitpid(pid, &r.status, 0) < 0 && errno == EINTR) {
  }
  return r;
}

// Vets the scene in a child process: a crash or a hang is that scene's failure, with why.
Outcome runScene(const Scene& s, double timeout_s) {
  Outcome o;
  if (!s.problem.empty()) {
    o.differences = {s.problem};
    return o;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const ChildRun c = runChild({"olp", "regress", "--scene-process", s.dir}, timeout_s);
    if (c.timed_out) {
      o.differences = {fmt::format("timed out after {} s (--timeout)", formatNumber(timeout_s))};
    } else if (WIFSIGNALED(c.status)) {
      const int sig = WTERMSIG(c.status);
      o.differences = {fmt::format("the scene's process ended on signal {} ({})", sig,
                                   ::strsignal(sig))};
      if (const std::string l = lastLine(c.err); !l.empty()) o.differences.push_back(l);
    } else {
      try {
        o = outcomeFrom(nlohmann::json::parse(c.out));
      } catch (const std::exception&) {
        o.differences = {fmt::format("the scene's process exited with status {} and no outcome{}",
                                     WEXITSTATUS(c.status),
                                     lastLine(c.err).empty() ? "" : ": " + lastLine(c.err))};
      }
    }
  } catch (const std::exception& e) {
    o.differences = {fmt::format("internal error: {}", e.what())};
  }
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\n': out += "&#10;"; break;
      default:
        // XML 1.0 has no other control characters.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r') out += '?';
        else out += c;
    }
  }
  return out;
}

// "K/N" of --shard: the K-th of N slices, 1 <= K <= N.
std::pair<size_t, size_t> parseShard(const std::string& s) {
  const size_t slash = s.find('/');
  const auto k = slash == std::string::npos ? std::nullopt : parseInt(s.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : parseInt(s.substr(slash + 1));
  if (!k || !n || *n < 1 || *k < 1 || *k > *n)
    throw InputError(fmt::format("--shard: expected K/N with 1 <= K <= N (2/4), got '{}'", s));
  return {static_cast<size_t>(*k), static_cast<size_t>(*n)};
}

// The scenes of shard K of N: every N-th scene in path order, starting at the K-th, so that
// each runner of a CI matrix takes its own slice and the slices together are the whole suite.
std::vector<Scene> shardOf(std::vector<Scene> scenes, size_t k, size_t n) {
  // By path, whatever the order of the folders on the command line.
  std::stable_sort(scenes.begin(), scenes.end(),
                   [](const Scene& a, const Scene& b) { return a.dir < b.dir; });
  std::vector<Scene> out;
  for (size_t i = k - 1; i < scenes.size(); i += n) out.push_back(scenes[i]);
  return out;
}

std::string junitXml(const std::vector<Scene>& scenes, const std::vector<Outcome>& outcomes,
                     const std::string& suite) {
  size_t failures = 0;
  double total = 0;
  for (const Outcome& o : outcomes) {
    failures += o.passed ? 0 : 1;
    total += o.wall_s;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += fmt::format("<testsuites tests=\"{}\" failures=\"{}\" errors=\"0\" time=\"{:.3f}\">\n",
                   scenes.size(), failures, total);
  x += fmt::format(
      "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"0\" "
      "time=\"{:.3f}\">\n",
      xmlEscape(suite), scenes.size(), failures, total);
  for (size_t i = 0; i < scenes.size(); ++i) {
    const Outcome& o = outcomes[i];
    x += fmt::format("    <testcase classname=\"scenes\" name=\"{}\" time=\"{:.3f}\"",
                     xmlEscape(scenes[i].dir), o.wall_s);
    if (o.passed) {
      x += "/>\n";
      continue;
    }
    std::string all;
    for (const std::string& d : o.differences) all += d + "\n";
    x += fmt::format(">\n      <failure message=\"{}\" type=\"{}\">{}</failure>\n    </testcase>\n",
                     xmlEscape(o.differences.empty() ? "" : o.differences.front()),
                     o.loaded ? "difference" : "error", xmlEscape(all));
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace

// over 100 lines: the subcommand's options, each with its help text, then its run; one list
// read in the order the help prints it.
Command addRegress(CLI::App& parent) {
  struct Opts {
    std::vector<std::string> dirs;
    std::string junit;
    bool update = false;
    unsigned jobs = 0;
    std::string shard;
    double timeout = 300;
    std::string scene_process;  ///< the child's side: vet this one scene, print its outcome
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "regress", "Vet every scene under the folders (a folder with one .olp, one .pts and an "
                 "expect.json) and compare each outcome with its expect.json. Exit 0 when all "
                 "match, 1 when any differs or does not load");
  app->add_option("DIR", o->dirs, "folders to search for scenes, recursively");
  app->add_option("--timeout", o->timeout,
                  "seconds a scene may take before it is stopped and failed (default 300)");
  // How a scene's own process is run (this program, again): not for users.
  app->add_option("--scene-process", o->scene_process)->group("");
  app->add_option("--junit", o->junit, "write a JUnit XML report to FILE");
  app->add_flag("--update", o->update,
                "rewrite each differing scene's expect.json from what was found");
  app->add_option("--jobs", o->jobs, "scenes vetted at once (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  app->add_option("--shard", o->shard,
                  "run only the K-th of N slices of the scenes (K/N: every N-th scene in path "
                  "order from the K-th), for a CI matrix of N runners");
  return {app, [o]() {
            if (!o->scene_process.empty()) {
              std::optional<Scene> s = sceneIn(o->scene_process);
              Outcome out;
              if (!s || !s->problem.empty()) {
                out.differences = {s ? s->problem : "not a scene"};
              } else {
                testFault(*s);
                out = runSceneHere(*s);
              }
              std::cout << jsonText(outcomeJson(out))
                        << "\n";
              return kOk;
            }
            if (o->dirs.empty()) throw InputError("regress: expected at least one folder (DIR)");
            if (!(std::isfinite(o->timeout) && o->timeout > 0))
              throw InputError(fmt::format("--timeout: expected a positive number of seconds, got {}",
                                           formatNumber(o->timeout)));
            std::vector<Scene> scenes = findScenes(o->dirs);
            std::string suite = "olp regress";
            if (!o->shard.empty()) {
              const auto [k, n] = parseShard(o->shard);
              scenes = shardOf(scenes, k, n);
              suite += fmt::format(" (shard {}/{})", k, n);
            }
            unsigned jobs = o->jobs ? o->jobs : std::max(1u, std::thread::hardware_concurrency());
            jobs = std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(scenes.size())));

            std::vector<Outcome> outcomes(scenes.size());
            std::mutex m;
            std::condition_variable cv;
            size_t next = 0;
            auto worker = [&]() {
              for (;;) {
                size_t i;
                {
                  std::lock_guard lock(m);
                  if (next >= scenes.size()) return;
                  i = next++;
                }
                Outcome out = runScene(scenes[i], o->timeout);
                {
                  std::lock_guard lock(m);
                  outcomes[i] = std::move(out);
                  outcomes[i].done = true;
                }
                cv.notify_all();
              }
            };
            std::vector<std::jthread> threads;  // joined on the way out, also on a throw
            for (unsigned t = 0; t < jobs; ++t) threads.emplace_back(worker);

            const bool progress = isatty(STDERR_FILENO);
            std::vector<OutputFile> outputs;  // written all or none, after every scene ran
            size_t passed = 0, failed = 0;
            for (size_t i = 0; i < scenes.size(); ++i) {
              {
                std::unique_lock lock(m);
                cv.wait(lock, [&] { return outcomes[i].done; });
              }
              const Scene& s = scenes[i];
              Outcome& r = outcomes[i];
              if (progress) std::cerr << "\r\033[K" << std::flush;
              if (r.passed) {
                ++passed;
                std::cout << fmt::format("PASS {}  (verdict {}, {} finding{}, {:.1f} ms)\n", s.dir,
                                         r.verdict, r.findings, r.findings == 1 ? "" : "s",
                                         r.elapsed_ms);
              } else {
                ++failed;
                std::cout << fmt::format("FAIL {}: {}\n", s.dir, r.differences.front());
                for (size_t k = 1; k < r.differences.size(); ++k)
                  std::cout << "    " << r.differences[k] << "\n";
                if (o->update && r.loaded && r.expectation)
                  outputs.push_back({s.expect, r.expectation->dump(2) + "\n"});
              }
              std::cout << std::flush;
              if (progress && i + 1 < scenes.size())
                std::cerr << fmt::format("[{}/{}] {}", i + 1, scenes.size(), scenes[i + 1].dir)
                          << std::flush;
            }
            threads.clear();
            if (progress) std::cerr << "\r\033[K" << std::flush;
            const size_t updated = outputs.size();
            if (!o->junit.empty()) outputs.push_back({o->junit, junitXml(scenes, outcomes, suite)});
            writeFilesAtomically(outputs);
            for (size_t k = 0; k < updated; ++k)
              std::cout << fmt::format("updated {}\n", outputs[k].path.generic_string());
            std::cout << fmt::format("{} passed, {} failed\n", passed, failed);
            return failed ? kNegative : kOk;
          }};
}

}  // namespace olp::cli
