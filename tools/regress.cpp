// olp regress: vets every scene under the given folders and compares each outcome with the
// scene's expect.json (a scene: a folder with one .olp, one program (.pts, .mvm or .bas) and an expect.json).

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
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
  Report report;
};

// The scene in `dir`, if it is one: exactly one .olp, one program (.pts or Movemaster) and an
// expect.json.
std::optional<Scene> sceneIn(const fs::path& dir) {
  std::vector<fs::path> olp, pts;
  bool expect = false;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const fs::path& p = e.path();
    if (p.extension() == ".olp") olp.push_back(p);
    if (p.extension() == ".pts" || movemaster::hasMovemasterExtension(p)) pts.push_back(p);
    if (p.filename() == "expect.json") expect = true;
  }
  if (olp.size() != 1 || pts.size() != 1 || !expect) return std::nullopt;
  const fs::path d = dir.lexically_normal();
  std::string name = d.generic_string();
  while (name.size() > 1 && name.back() == '/') name.pop_back();
  return Scene{name, olp[0].generic_string(), pts[0].generic_string(),
               (dir / "expect.json").generic_string()};
}

std::vector<Scene> findScenes(const std::vector<std::string>& dirs) {
  std::vector<Scene> scenes;
  for (const std::string& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) throw InputError(fmt::format("{}: not a folder", d));
    std::vector<Scene> found;
    if (auto s = sceneIn(d)) found.push_back(*s);
    for (auto it = fs::recursive_directory_iterator(d, fs::directory_options::skip_permission_denied);
         it != fs::recursive_directory_iterator(); ++it)
      if (it->is_directory())
        if (auto s = sceneIn(it->path())) found.push_back(*s);
    std::sort(found.begin(), found.end(),
              [](const Scene& a, const Scene& b) { return a.dir < b.dir; });
    scenes.insert(scenes.end(), found.begin(), found.end());
  }
  if (scenes.empty()) throw InputError("no scenes found (a folder with one .olp, one program (.pts, .mvm or .bas) and an expect.json)");
  return scenes;
}

Outcome runScene(const Scene& s) {
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Cell cell = loadCellFile(s.cell);
    const Program prog = loadProgramFor(s.program, cell);
    VetOptions vo;
    vo.jobs = 1;  // the scenes run in parallel, each on one thread
    o.report = runVet(cell, prog, s.cell, s.program, vo).report;
    o.loaded = true;
    o.verdict = o.report.verdict();
    o.findings = o.report.findings.size();
    o.elapsed_ms = o.report.elapsed_ms;
    o.differences = compareExpectation(o.report, loadExpectation(s.expect), s.expect);
    o.passed = o.differences.empty();
  } catch (const InputError& e) {
    o.differences = {e.what()};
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

Command addRegress(CLI::App& parent) {
  struct Opts {
    std::vector<std::string> dirs;
    std::string junit;
    bool update = false;
    unsigned jobs = 0;
    std::string shard;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "regress", "Vet every scene under the folders (a folder with one .olp, one .pts and an "
                 "expect.json) and compare each outcome with its expect.json. Exit 0 when all "
                 "match, 1 when any differs or does not load");
  app->add_option("DIR", o->dirs, "folders to search for scenes, recursively")->required();
  app->add_option("--junit", o->junit, "write a JUnit XML report to FILE");
  app->add_flag("--update", o->update,
                "rewrite each differing scene's expect.json from what was found");
  app->add_option("--jobs", o->jobs, "scenes vetted at once (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  app->add_option("--shard", o->shard,
                  "run only the K-th of N slices of the scenes (K/N: every N-th scene in path "
                  "order from the K-th), for a CI matrix of N runners");
  return {app, [o]() {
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
                Outcome out = runScene(scenes[i]);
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
                if (o->update && r.loaded) {
                  writeFileAtomically(s.expect, expectationFromReport(r.report).dump(2) + "\n");
                  std::cout << fmt::format("    updated {}\n", s.expect);
                }
              }
              std::cout << std::flush;
              if (progress && i + 1 < scenes.size())
                std::cerr << fmt::format("[{}/{}] {}", i + 1, scenes.size(), scenes[i + 1].dir)
                          << std::flush;
            }
            threads.clear();
            if (progress) std::cerr << "\r\033[K" << std::flush;
            std::cout << fmt::format("{} passed, {} failed\n", passed, failed);
            if (!o->junit.empty()) writeFileAtomically(o->junit, junitXml(scenes, outcomes, suite));
            return failed ? kNegative : kOk;
          }};
}

}  // namespace olp::cli
