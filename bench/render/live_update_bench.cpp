// Cost of Renderer::update(snapshot), the per-frame live update, on the
// combined scene at the shipped render resolutions (fabric 160 quads per
// side, the scene's glaze map): tool and turntable only (the fabric field
// unchanged, so its upload is skipped), and everything changing each frame
// (fabric re-displaced and uploaded, glaze texture uploaded). CPU time of the
// call plus glFinish; on llvmpipe the "GPU" upload is a CPU memcpy too.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "bench/render/bench_context.hpp"
#include "engine/model.hpp"
#include "engine/render/renderer.hpp"
#include "engine/scene/scene.hpp"
#include "engine/snapshot.hpp"

namespace heritage::render {
namespace {

void BM_LiveUpdate(benchmark::State& state) {
  bench::bench_context().make_current();
  const bool everything = state.range(0) != 0;
  auto scene = engine::load_scene(std::string(HERITAGE_SOURCE_DIR) + "/protocols/scenes/combined_test.json");
  auto model = scene.ok() ? engine::Model::build(*scene) : common::Result<engine::Model>(scene.error());
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", model.error().message().c_str());
    std::exit(1);
  }
  auto renderer = Renderer::create(build_render_scene(*scene, {}));
  if (!renderer.ok()) {
    std::fprintf(stderr, "%s\n", renderer.error().message().c_str());
    std::exit(1);
  }
  engine::Snapshot snap = engine::make_snapshot(*model);
  (*renderer)->update(snap);
  int frame = 0;
  for (auto _ : state) {
    ++frame;
    snap.tool_m.x += 1e-5;
    snap.vase_angle_rad += 0.01;
    if (everything) {
      for (std::size_t i = 0; i < snap.fabric_displacement_m.size(); ++i)
        snap.fabric_displacement_m[i] = -1e-6f * static_cast<float>((frame + static_cast<int>(i)) % 50);
      for (std::size_t i = 0; i < snap.glaze_thickness_m.size(); ++i) snap.glaze_thickness_m[i] += 1e-8f;
    }
    (*renderer)->update(snap);
    glFinish();
  }
  state.counters["fabric_nodes"] = static_cast<double>(snap.fabric_displacement_m.size());
  state.counters["glaze_texels"] = static_cast<double>(snap.glaze_thickness_m.size());
  state.SetLabel(std::string(everything ? "fabric+glaze+poses" : "poses only") +
                 (bench::bench_context().is_software() ? " (llvmpipe: CPU)" : ""));
}

BENCHMARK(BM_LiveUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

}  // namespace
}  // namespace heritage::render
