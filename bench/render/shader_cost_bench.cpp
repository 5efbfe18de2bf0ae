// Frame time of Kajiya-Kay and Cook-Torrance against the Blinn-Phong
// baseline on the same pixels: the silk patch of silk_embroidery.json, seen
// from the default camera, drawn with each model in turn (same mesh, same
// thread map, same framebuffer). Each benchmark interleaves frames of its
// model with Blinn-Phong frames and reports the ratio, so drift in machine
// load cancels. The seed saw a 14 % frame-rate drop (ratio about 1.16); our
// goal is <= 1.05. On llvmpipe this measures the CPU rasterizer.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>

#include "bench/render/bench_context.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/offscreen_target.hpp"
#include "engine/render/renderer.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::render {
namespace {

struct Setup {
  std::unique_ptr<Renderer> renderer;
  CameraView camera;
  LightSetup light;
};

Setup make(ShadingModel model, int width, int height, ThreadMapFormat format) {
  auto scene = engine::load_scene(std::string(HERITAGE_SOURCE_DIR) + "/protocols/scenes/silk_embroidery.json");
  if (!scene.ok()) {
    std::fprintf(stderr, "%s\n", scene.error().message().c_str());
    std::exit(1);
  }
  RenderSceneOptions opts;
  opts.shader_override = model;
  opts.thread_map_format = format;
  RenderScene rs = build_render_scene(*scene, {}, opts);
  // Only the fabric: the pixels all three models shade.
  std::erase_if(rs.objects, [](const RenderObject& o) { return o.role != ObjectRole::fabric; });
  RenderRequest req;
  req.width_px = width;
  req.height_px = height;
  const auto view = resolve_view(rs, req);
  Setup s;
  auto r = Renderer::create(rs);
  if (!r.ok()) {
    std::fprintf(stderr, "%s\n", r.error().message().c_str());
    std::exit(1);
  }
  s.renderer = std::move(r).value();
  s.camera = {view.camera.view(), view.camera.projection(static_cast<float>(width) / static_cast<float>(height)),
              view.camera.eye_position_m()};
  s.light = view.light;
  return s;
}

// Process CPU time [ms]: every llvmpipe thread's, so on a loaded machine it
// counts the work rather than the waiting.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

struct FrameCost {
  double wall_ms = 0, cpu_ms = 0;
};

FrameCost frame_cost(Setup& s, OffscreenTarget& target) {
  target.bind();
  const double c0 = process_cpu_ms();
  const auto t0 = std::chrono::steady_clock::now();
  (void)s.renderer->draw(s.camera, s.light);
  glFinish();
  return {std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(),
          process_cpu_ms() - c0};
}

void BM_ShaderFrameTime(benchmark::State& state) {
  bench::bench_context().make_current();
  const auto model = static_cast<ShadingModel>(state.range(0));
  const int w = static_cast<int>(state.range(1)), h = w * 3 / 4;
  const auto format = state.range(2) == 0 ? ThreadMapFormat::rgba16f : ThreadMapFormat::rgba8;
  Setup subject = make(model, w, h, format);
  Setup baseline = make(ShadingModel::blinn_phong, w, h, format);
  OffscreenTarget target(w, h, ColorFormat::rgba8);
  for (int i = 0; i < 3; ++i) {  // warm-up: shader JIT, texture upload
    frame_cost(subject, target);
    frame_cost(baseline, target);
  }
  double subject_ms = 0, baseline_ms = 0, subject_cpu_ms = 0, baseline_cpu_ms = 0;
  for (auto _ : state) {
    const FrameCost a = frame_cost(subject, target);
    state.PauseTiming();
    const FrameCost b = frame_cost(baseline, target);
    state.ResumeTiming();
    subject_ms += a.wall_ms;
    subject_cpu_ms += a.cpu_ms;
    baseline_ms += b.wall_ms;
    baseline_cpu_ms += b.cpu_ms;
  }
  subject.renderer->surface_timer().collect(true);
  baseline.renderer->surface_timer().collect(true);
  const double n = static_cast<double>(state.iterations());
  state.counters["frame_ms"] = subject_ms / n;
  state.counters["blinn_phong_ms"] = baseline_ms / n;
  state.counters["ratio_vs_blinn_phong"] = subject_ms / baseline_ms;
  state.counters["cpu_ratio_vs_blinn_phong"] = subject_cpu_ms / baseline_cpu_ms;
  state.counters["gpu_timer_ratio"] =
      subject.renderer->surface_timer().median_ms().value_or(0.0) /
      std::max(1e-9, baseline.renderer->surface_timer().median_ms().value_or(0.0));
  state.SetLabel(std::string(to_string(model)) + (format == ThreadMapFormat::rgba16f ? " rgba16f" : " rgba8") +
                 (bench::bench_context().is_software() ? " (llvmpipe: CPU)" : ""));
}

// The same comparison with the models alternating in blocks of 20 frames
// instead of frame by frame: a check that the per-frame interleaving (a
// program switch before every frame) does not bias the ratio.
void BM_ShaderFrameTimeBlocks(benchmark::State& state) {
  bench::bench_context().make_current();
  const auto model = static_cast<ShadingModel>(state.range(0));
  const int w = static_cast<int>(state.range(1)), h = w * 3 / 4;
  Setup subject = make(model, w, h, ThreadMapFormat::rgba8);
  Setup baseline = make(ShadingModel::blinn_phong, w, h, ThreadMapFormat::rgba8);
  OffscreenTarget target(w, h, ColorFormat::rgba8);
  for (int i = 0; i < 3; ++i) {
    frame_cost(subject, target);
    frame_cost(baseline, target);
  }
  constexpr int kBlockFrames = 20;
  double subject_ms = 0, baseline_ms = 0;
  for (auto _ : state) {
    for (int i = 0; i < kBlockFrames; ++i) subject_ms += frame_cost(subject, target).wall_ms;
    state.PauseTiming();
    for (int i = 0; i < kBlockFrames; ++i) baseline_ms += frame_cost(baseline, target).wall_ms;
    state.ResumeTiming();
  }
  const double frames = static_cast<double>(state.iterations()) * kBlockFrames;
  state.counters["frame_ms"] = subject_ms / frames;
  state.counters["blinn_phong_ms"] = baseline_ms / frames;
  state.counters["ratio_vs_blinn_phong"] = subject_ms / baseline_ms;
  state.SetLabel(std::string(to_string(model)) + " rgba8, blocks of 20" +
                 (bench::bench_context().is_software() ? " (llvmpipe: CPU)" : ""));
}

BENCHMARK(BM_ShaderFrameTimeBlocks)
    ->ArgsProduct({{static_cast<int>(ShadingModel::kajiya_kay), static_cast<int>(ShadingModel::cook_torrance),
                    static_cast<int>(ShadingModel::blinn_phong)},
                   {960}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

BENCHMARK(BM_ShaderFrameTime)
    ->ArgsProduct({{static_cast<int>(ShadingModel::kajiya_kay), static_cast<int>(ShadingModel::cook_torrance),
                    static_cast<int>(ShadingModel::blinn_phong)},
                   {320, 960},
                   {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

}  // namespace
}  // namespace heritage::render
