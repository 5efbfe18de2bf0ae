// engine::step cost per tick for the three shipped scenes (absent effects
// should cost nothing), and three accuracy knobs against their time cost, each
// reported as `heritage bench report` reads it (bench/knob.hpp: the counter
// "error", the label with the setting and whether it is the shipped scene's):
//   - contact_segments, the contact profile's resolution (profile_samples):
//     penetration error of the sampled surface against a 16384-segment
//     reference [um];
//   - fabric_grid (grid_nodes): displacement error after 0.5 s of pressing
//     against a 129 x 129 reference grid [um];
//   - glaze_deposition_period (deposition_period_s): the largest thickness
//     error after 20 s of glazing against a deposit every step [% of the
//     peak thickness]; the time is the step's on that glazing path.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "bench/engine/stitch_path.hpp"
#include "bench/knob.hpp"
#include "engine/model.hpp"
#include "engine/physics/glaze_map.hpp"
#include "engine/scene/scene.hpp"
#include "engine/state.hpp"
#include "engine/step.hpp"

namespace heritage::engine {
namespace {

Scene shipped(const char* name) {
  auto s = load_scene(std::string(HERITAGE_SOURCE_DIR) + "/protocols/scenes/" + name);
  if (!s.ok()) std::abort();
  return *s;
}

Model build(const Scene& s) {
  auto m = Model::build(s);
  if (!m.ok()) std::abort();
  return std::move(m).value();
}

DeviceSample at(glm::dvec3 p, glm::dvec3 v) { return bench::device_at(p, v); }

// 20 s of glazing: the brush pressed ~0.3 mm into the turning vase, sweeping up and down.
std::vector<DeviceSample> glazing_path(const Scene& s) {
  const physics::VaseSurface surface = physics::VaseSurface::build(*s.vase);
  std::vector<DeviceSample> out;
  glm::dvec3 prev{0.0};
  for (int i = 0; i < 20000; ++i) {
    const double t = i * 1e-3;
    const double h = 0.02 + 0.04 * (0.5 + 0.5 * std::sin(0.5 * t));
    const double r = surface.radius_at(h) - 0.0003;
    const glm::dvec3 p = s.vase->base_center_m + glm::dvec3(r * std::cos(0.2 * t), h, r * std::sin(0.2 * t));
    out.push_back(at(p, i ? (p - prev) / 1e-3 : glm::dvec3(0.0)));
    prev = p;
  }
  return out;
}

using bench::stitching_path;  // strokes down through each stencil target and back, 0.4 s each

void run_path(benchmark::State& bs, const Model& model, const std::vector<DeviceSample>& path) {
  State state = make_state(model);
  std::size_t i = 0;
  for (auto _ : bs) {
    const ForceCommand f = step(model, state, path[i], 1e-3);
    benchmark::DoNotOptimize(f);
    state.events.clear();
    if (++i == path.size()) {
      i = 0;
      bs.PauseTiming();
      state = make_state(model);
      bs.ResumeTiming();
    }
  }
  bs.counters["state_bytes"] = static_cast<double>(memory_bytes(state));
  bs.counters["effects"] = model.effects().simulated().size();
}

void BM_Step_Ceramic(benchmark::State& bs) {
  const Scene s = shipped("ceramic_glazing.json");
  const Model m = build(s);
  run_path(bs, m, glazing_path(s));
}
void BM_Step_Embroidery(benchmark::State& bs) {
  const Model m = build(shipped("silk_embroidery.json"));
  run_path(bs, m, stitching_path(m));
}
void BM_Step_Combined_GlazingPath(benchmark::State& bs) {
  const Scene s = shipped("combined_test.json");
  const Model m = build(s);
  run_path(bs, m, glazing_path(s));
}
void BM_Step_Combined_StitchingPath(benchmark::State& bs) {
  const Model m = build(shipped("combined_test.json"));
  run_path(bs, m, stitching_path(m));
}
// The combined scene on the glazing path, with every effect but the vase's removed:
// the cost left is that of an empty step.
void BM_Step_EmptyScene(benchmark::State& bs) {
  Scene s = shipped("ceramic_glazing.json");
  s.effects = EffectSet{Effect::shading_cook_torrance};
  s.glazing.reset();
  const Model m = build(s);
  run_path(bs, m, glazing_path(shipped("ceramic_glazing.json")));
}

// ---- Knob 1: contact profile resolution ----------------------------------------

// A press along the profile at a true (smooth-surface) depth of 1 mm; the force
// error divided by k is the sampled surface's penetration error.
std::vector<DeviceSample> profile_press(const Scene& s) {
  std::vector<DeviceSample> out;
  const double top = s.vase->profile.back().height_m;
  for (int i = 0; i < 4000; ++i) {
    const double h = 0.005 + (top - 0.01) * i / 3999.0;
    const double r = physics::profile_radius_m(*s.vase, h);
    // Along the exact normal of the smooth profile.
    const double dr = (physics::profile_radius_m(*s.vase, h + 1e-6) - physics::profile_radius_m(*s.vase, h - 1e-6)) / 2e-6;
    const glm::dvec2 n = glm::normalize(glm::dvec2(1.0, -dr));
    const glm::dvec2 q = glm::dvec2(r, h) - 0.001 * n;
    out.push_back(at(s.vase->base_center_m + glm::dvec3(q.x, q.y, 0.0), glm::dvec3(0.0)));
  }
  return out;
}

std::vector<double> press_forces(const Scene& s, const std::vector<DeviceSample>& path) {
  const Model m = build(s);
  State state = make_state(m);
  step(m, state, at(s.vase->base_center_m + glm::dvec3(0.08, 0.01, 0.0), glm::dvec3(0.0)), 1e-3);
  std::vector<double> f;
  for (const auto& p : path) f.push_back(glm::length(step(m, state, p, 1e-3).force_N));
  return f;
}

void BM_ContactProfileResolution(benchmark::State& bs) {
  Scene s = shipped("ceramic_glazing.json");
  s.effects = EffectSet{Effect::rigid_contact, Effect::shading_cook_torrance};
  s.glazing.reset();
  s.vase->contact.damping_Ns_per_m = 0;
  s.vase->contact.friction_coefficient = 0;
  const auto path = profile_press(s);
  Scene ref = s;
  ref.vase->profile_samples = 16384;
  static const std::vector<double> f_ref = press_forces(ref, path);  // computed once for all args
  const int shipped_samples = s.vase->profile_samples;
  s.vase->profile_samples = static_cast<int>(bs.range(0));
  const auto f = press_forces(s, path);
  double max_err = 0;
  for (std::size_t i = 1; i < f.size(); ++i) max_err = std::max(max_err, std::fabs(f[i] - f_ref[i]));
  const Model m = build(s);
  State state = make_state(m);
  step(m, state, path[0], 1e-3);
  std::size_t i = 0;
  for (auto _ : bs) {
    benchmark::DoNotOptimize(step(m, state, path[i], 1e-3));
    if (++i == path.size()) i = 0;
  }
  bench::report_knob(bs,
                     {.knob = "contact_segments", .value = std::to_string(s.vase->profile_samples) + " segments",
                      .is_default = s.vase->profile_samples == shipped_samples, .error_unit = "um"},
                     max_err / s.vase->contact.stiffness_N_per_m * 1e6);
}

// ---- Knob 2: fabric grid resolution ----------------------------------------------

// Press the needle 2 mm in at (10 mm, 5 mm) for 0.5 s; sample the displacement
// (bilinear) on a ring of probes 5-30 mm from the needle.
std::vector<double> fabric_probe(const Scene& base, int nodes, int ticks) {
  Scene s = base;
  s.hoop->fabric.grid_nodes = nodes;
  const Model m = build(s);
  State state = make_state(m);
  const glm::dvec3 c = s.hoop->center_m + glm::dvec3(0.01, 0.0, 0.005);
  step(m, state, at(c + glm::dvec3(0, 0.001, 0), glm::dvec3(0.0)), 1e-3);
  for (int i = 0; i < ticks; ++i) step(m, state, at(c - glm::dvec3(0, 0.002, 0), glm::dvec3(0.0)), 1e-3);
  const auto& g = *m.fabric();
  std::vector<double> out;
  const double half = 0.5 * g.spacing_m() * (g.nodes_per_side() - 1);
  for (double r : {0.005, 0.01, 0.02, 0.03}) {
    for (int k = 0; k < 8; ++k) {
      const double x = 0.01 + r * std::cos(k * M_PI / 4), z = 0.005 + r * std::sin(k * M_PI / 4);
      if (std::hypot(x, z) > s.hoop->radius_m * 0.95) continue;
      const double u = (x + half) / g.spacing_m(), v = (z + half) / g.spacing_m();
      const int i0 = static_cast<int>(std::floor(u)), j0 = static_cast<int>(std::floor(v));
      const double fu = u - i0, fv = v - j0;
      auto w = [&](int i, int j) { return state.fabric->displacement_m[static_cast<std::size_t>(g.index(i, j))]; };
      out.push_back((1 - fu) * (1 - fv) * w(i0, j0) + fu * (1 - fv) * w(i0 + 1, j0) + (1 - fu) * fv * w(i0, j0 + 1) +
                    fu * fv * w(i0 + 1, j0 + 1));
    }
  }
  return out;
}

void BM_FabricGridResolution(benchmark::State& bs) {
  Scene s = shipped("silk_embroidery.json");
  s.hoop->puncture.yield_force_N = 100;  // keep pressing in phase 1
  const int nodes = static_cast<int>(bs.range(0));
  Scene converged = s;
  converged.hoop->fabric.solver_sweeps = 100;
  static const std::vector<double> ref = fabric_probe(converged, 129, 500);  // computed once for all args
  const auto got = fabric_probe(s, nodes, 500);
  double max_err = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) max_err = std::max(max_err, std::fabs(got[i] - ref[i]));
  // Time the fabric step under load: the needle held in the fabric.
  s.hoop->fabric.grid_nodes = nodes;
  s.embroidery.reset();
  const Model m = build(s);
  State state = make_state(m);
  const glm::dvec3 c = s.hoop->center_m + glm::dvec3(0.01, 0.0, 0.005);
  step(m, state, at(c + glm::dvec3(0, 0.001, 0), glm::dvec3(0.0)), 1e-3);
  const DeviceSample pressed = at(c - glm::dvec3(0, 0.002, 0), glm::dvec3(0.0));
  for (auto _ : bs) benchmark::DoNotOptimize(step(m, state, pressed, 1e-3));
  const int shipped_nodes = shipped("silk_embroidery.json").hoop->fabric.grid_nodes;
  bench::report_knob(bs,
                     {.knob = "fabric_grid", .value = std::to_string(nodes) + " x " + std::to_string(nodes) + " nodes",
                      .is_default = nodes == shipped_nodes, .error_unit = "um"},
                     max_err * 1e6);
  bs.counters["nodes"] = nodes * nodes;
}

// ---- Knob 3: glaze deposition period ----------------------------------------------

// The glazing scene at a deposition period, with a layer target the brush
// never reaches, so the task never ends on the path.
Model glazing_model(Scene s, double period_s) {
  s.glazing->deposition_period_s = period_s;
  s.glazing->target_thickness_m = 1.0;
  return build(s);
}

// The thickness map after the glazing path (20 s), the open period flushed.
std::vector<double> glaze_after_path(const Scene& s, double period_s, const std::vector<DeviceSample>& path) {
  const Model m = glazing_model(s, period_s);
  State state = make_state(m);
  for (const auto& p : path) {
    step(m, state, p, 1e-3);
    state.events.clear();
  }
  physics::glaze_flush(*m.vase_surface(), *m.glaze_map(), *state.glaze);  // as the task's end would
  return state.glaze->thickness_m;
}

void BM_GlazeDepositionPeriod(benchmark::State& bs) {
  const Scene s = shipped("ceramic_glazing.json");
  const auto path = glazing_path(s);
  static const std::vector<double> ref = glaze_after_path(s, 0.0, path);  // every step; computed once for all args
  const double period_s = 1e-3 * static_cast<double>(bs.range(0));
  const auto got = glaze_after_path(s, period_s, path);
  const double peak = *std::max_element(ref.begin(), ref.end());
  double max_err = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) max_err = std::max(max_err, std::fabs(got[i] - ref[i]));
  run_path(bs, glazing_model(s, period_s), path);
  const double shipped_s = s.glazing->deposition_period_s;
  bench::report_knob(bs,
                     {.knob = "glaze_deposition_period", .value = std::to_string(bs.range(0)) + " ms",
                      .is_default = std::fabs(period_s - shipped_s) < 1e-12, .error_unit = "% of peak"},
                     100.0 * max_err / peak);
  bs.counters["peak_thickness_um"] = peak * 1e6;
}

BENCHMARK(BM_Step_EmptyScene)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Step_Ceramic)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Step_Embroidery)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Step_Combined_GlazingPath)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Step_Combined_StitchingPath)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_ContactProfileResolution)->RangeMultiplier(2)->Range(8, 2048);
BENCHMARK(BM_GlazeDepositionPeriod)->Arg(0)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64);
BENCHMARK(BM_FabricGridResolution)->Arg(9)->Arg(13)->Arg(17)->Arg(21)->Arg(33)->Arg(49)->Arg(65);

}  // namespace
}  // namespace heritage::engine
