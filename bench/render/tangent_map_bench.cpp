// Tangent-map resolution against highlight error. The satin thread map of
// silk_embroidery.json is baked at a resolution, sampled bilinearly (as
// GL_LINEAR does) at 512 x 512 points over the stencil, and the Kajiya-Kay
// highlight (Eq. 2, specular term) computed with the sampled tangent is
// compared with the one from the analytic tangent field (satin_thread_at at
// the point itself). Second argument: the GPU storage (0: rgba16f, 1:
// rgba8), modelled by quantizing the texels as that format stores them
// before filtering (the mip chain is not modelled: these samples are at
// about one texel per sample or coarser). Reported: mean and
// 99th-percentile absolute error of the highlight, the map's GPU memory, and
// the time to bake it (the counters); the benchmark time is the bake. The
// knob tangent_map_size of `heritage bench report` (bench/knob.hpp): counter
// "error" is the mean highlight error, one series per storage format, the
// default that of RenderSceneOptions.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "bench/knob.hpp"
#include "engine/render/brdf_reference.hpp"
#include "engine/render/embroidery_mesh.hpp"
#include "engine/render/render_scene.hpp"
#include "engine/render/textures.hpp"
#include "engine/scene/scene.hpp"
#include "engine/tasks/stencil.hpp"

namespace heritage::render {
namespace {

glm::vec4 bilinear(const ThreadMap& map, glm::vec2 uv) {
  const float x = uv.x * static_cast<float>(map.width) - 0.5f, y = uv.y * static_cast<float>(map.height) - 0.5f;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  auto at = [&](int i, int j) {
    i = std::clamp(i, 0, map.width - 1);
    j = std::clamp(j, 0, map.height - 1);
    return map.texels[static_cast<std::size_t>(j * map.width + i)];
  };
  return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy);
}

void BM_TangentMapResolution(benchmark::State& state) {
  auto scene = engine::load_scene(std::string(HERITAGE_SOURCE_DIR) + "/protocols/scenes/silk_embroidery.json");
  if (!scene.ok() || !scene->hoop || !scene->embroidery) {
    state.SkipWithError("silk_embroidery.json did not load");
    return;
  }
  const engine::HoopSpec& hoop = *scene->hoop;
  engine::EmbroideryTaskSpec task = *scene->embroidery;
  const auto stencil = engine::tasks::make_stencil(hoop, task);
  const int res = static_cast<int>(state.range(0));
  const auto format = state.range(1) == 0 ? ThreadMapFormat::rgba16f : ThreadMapFormat::rgba8;
  const SatinStitchOptions opts;
  ThreadMap map;
  for (auto _ : state) {
    map = satin_thread_map(hoop, stencil, task.spacing_m, res, opts);
    benchmark::DoNotOptimize(map.texels.data());
  }
  for (glm::vec4& t : map.texels) t = stored_thread_texel(t, format);
  // GPU bytes: 8 or 4 per texel, +1/3 for the mips.
  const double gpu_bytes = static_cast<double>(map.texels.size()) *
                           (format == ThreadMapFormat::rgba16f ? 8.0 : 4.0) * 4.0 / 3.0;
  // The stencil's bounding box, padded by a stitch.
  glm::vec2 lo(1e9f), hi(-1e9f);
  for (const auto& t : stencil) {
    lo = glm::min(lo, glm::vec2(t.plane_m));
    hi = glm::max(hi, glm::vec2(t.plane_m));
  }
  lo -= glm::vec2(static_cast<float>(task.spacing_m));
  hi += glm::vec2(static_cast<float>(task.spacing_m));
  const float r = static_cast<float>(hoop.radius_m);
  brdf::KajiyaKay kk;
  kk.k_a = kk.k_d = 0.0f;
  kk.k_s = 1.0f;
  kk.p = static_cast<float>(std::get<engine::KajiyaKayShading>(scene->find_material("silk")->shading).exponent);
  const glm::vec3 n(0.0f, 1.0f, 0.0f), tg(1.0f, 0.0f, 0.0f);
  const glm::vec3 camera(0.02f, 0.25f, 0.2f);
  const glm::vec3 l = glm::normalize(glm::vec3(-0.5f, 0.6f, -0.3f));
  constexpr int kSamples = 512;
  std::vector<float> errors;
  errors.reserve(kSamples * kSamples);
  for (int j = 0; j < kSamples; ++j) {
    for (int i = 0; i < kSamples; ++i) {
      const glm::vec2 p = lo + (hi - lo) * glm::vec2((i + 0.5f) / kSamples, (j + 0.5f) / kSamples);
      const glm::vec2 uv((p.x + r) / (2.0f * r), (r - p.y) / (2.0f * r));
      const glm::vec3 pos(p.x, 0.0f, p.y);
      const glm::vec3 v = glm::normalize(camera - pos);
      const ThreadSample exact = satin_thread_at(hoop, stencil, task.spacing_m, opts, p);
      const glm::vec3 t_exact = brdf::thread_tangent(n, tg, {std::cos(exact.angle_rad), std::sin(exact.angle_rad)});
      const glm::vec4 texel = bilinear(map, uv);
      const glm::vec3 t_map = brdf::thread_tangent(n, tg, brdf::decode_thread_tangent(glm::vec2(texel)));
      const float a = brdf::shade_kajiya_kay(n, v, l, t_exact, kk, 1.0f, glm::vec3(1.0f)).r;
      const float b = brdf::shade_kajiya_kay(n, v, l, t_map, kk, 1.0f, glm::vec3(1.0f)).r;
      errors.push_back(std::abs(a - b));
    }
  }
  double mean = 0;
  for (float e : errors) mean += e;
  mean /= static_cast<double>(errors.size());
  const std::size_t q = errors.size() * 99 / 100;
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(q), errors.end());
  const RenderSceneOptions shipped;
  bench::report_knob(state,
                     {.knob = "tangent_map_size", .series = format == ThreadMapFormat::rgba16f ? "rgba16f" : "rgba8",
                      .value = std::to_string(res) + " texels",
                      .is_default = res == shipped.thread_map_resolution && format == shipped.thread_map_format,
                      .error_unit = "highlight (0-1)"},
                     mean);
  state.counters["p99_highlight_error"] = errors[q];
  state.counters["gpu_map_MiB"] = gpu_bytes / (1024.0 * 1024.0);
  state.counters["texel_mm"] = 2.0 * hoop.radius_m / res * 1e3;
}

BENCHMARK(BM_TangentMapResolution)
    ->ArgsProduct({{64, 128, 256, 512, 1024, 2048}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heritage::render
