// The 3D view's scene document for the pallet task: the time to build it from the vet's
// trace and its size, as the report inlines it (bytes, counters "bytes" and "frames"); and
// the whole page of `olp vet --html` without the vetting (counter "page_bytes", budget 2 MB).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/scene/html.hpp"
#include "engine/scene/scene.hpp"
#include "engine/viewer/viewer_assets.hpp"
#include "engine/vet/vet.hpp"
#include "robots/robots.hpp"

namespace {

struct Pallet {
  olp::Cell cell;
  olp::Program program;
  std::optional<olp::vet::VetResult> vet;
};

const Pallet& pallet() {
  static const Pallet* p = [] {
    auto* s = new Pallet;
    const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/pallet/";
    s->cell = olp::loadCell(dir + "pallet.olp", [](const std::string& model, const std::string& d) {
      return olp::robots::loadModel(model, {std::filesystem::path(d)});
    });
    s->program = olp::loadProgram(dir + "pallet.pts");
    olp::vet::VetSettings v;
    v.checks = s->cell.checks;
    s->vet.emplace(olp::vet::vetProgramTraced(s->cell, s->program, v, "pallet.olp", "pallet.pts"));
    return s;
  }();
  return *p;
}

olp::scene::SceneOptions options(const Pallet& p) {
  olp::scene::SceneOptions o;
  o.report = &p.vet->report;
  o.curve = &p.vet->trace.curve;
  return o;
}

void BM_SceneDocumentPallet(benchmark::State& state) {
  const Pallet& p = pallet();
  size_t bytes = 0, frames = 0;
  for (auto _ : state) {
    const nlohmann::json doc = olp::scene::sceneDocument(p.cell, p.vet->trace.motion, options(p));
    const std::string text = doc.dump();
    bytes = text.size();
    frames = doc["timeline"]["frames"];
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["frames"] = static_cast<double>(frames);
}

void BM_ReportPagePallet(benchmark::State& state) {
  const Pallet& p = pallet();
  size_t bytes = 0;
  for (auto _ : state) {
    olp::HtmlSettings hs;
    hs.view = olp::scene::viewerSection(
        olp::scene::sceneDocument(p.cell, p.vet->trace.motion, options(p)));
    const std::string page = olp::reportHtml(p.vet->report, p.vet->trace, hs);
    bytes = page.size();
    benchmark::DoNotOptimize(page.data());
  }
  state.counters["page_bytes"] = static_cast<double>(bytes);
  state.counters["bundle_bytes"] = static_cast<double>(olp::scene::viewerBundle().size());
}

}  // namespace

BENCHMARK(BM_SceneDocumentPallet)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReportPagePallet)->Unit(benchmark::kMillisecond);
