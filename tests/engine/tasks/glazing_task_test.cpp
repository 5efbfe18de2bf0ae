// The glazing task: the uniformity metric on analytic maps, a perfectly
// uniform pass giving 0 % uneven, coverage-based completion and the TCT.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/physics/glaze_map.hpp"
#include "engine/tasks/glazing_task.hpp"
#include "tests/engine/physics/test_scenes.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

using namespace testing_scenes;

// The deposition kernel as first written, with an exp per texel: the
// reference the factored kernel must match to rounding.
void reference_deposit(const physics::VaseSurface& surface, const physics::GlazeMap& map, physics::GlazeState& s,
                       const glm::dvec3& brush_m, double vase_angle_rad, double dt_s) {
  const glm::dvec2 q = surface.to_meridian(brush_m);
  const physics::VaseSurface::Closest c = surface.closest_local(q, s.surface_hint_edge);
  s.surface_hint_edge = c.edge;
  const double distance = surface.inside(q) ? -c.distance_m : c.distance_m;
  const GlazingTaskSpec& task = map.task();
  const double z = (distance - task.target_distance_m) / task.distance_sigma_m;
  if (std::fabs(z) > 3.0 || !surface.is_side_edge(c.edge)) return;
  const double rate = task.deposition_rate_m_per_s * std::exp(-0.5 * z * z);
  const glm::dvec3 r = brush_m - surface.base_center_m();
  double body = (std::atan2(r.z, r.x) - vase_angle_rad) / (2.0 * M_PI);
  body -= std::floor(body);
  const double foot_arc = surface.side_arc_m(c.edge, c.point);
  const double sigma = map.footprint_sigma_m();
  const double reach = 3.0 * sigma;
  const int w = map.width();
  for (int j = 0; j < map.height(); ++j) {
    const double da = map.row_arc_m(j) - foot_arc;
    if (std::fabs(da) > reach) continue;
    const double radius = map.row_radius_m(j);
    const double col_angle = 2.0 * M_PI / w;
    const int half = std::min(w / 2, static_cast<int>(std::ceil(reach / std::max(radius * col_angle, 1e-12))));
    const double foot_col = body * w - 0.5;
    const int c0 = static_cast<int>(std::floor(foot_col)) - half + 1;
    for (int ci = c0; ci < c0 + 2 * half; ++ci) {
      const double dl = (ci - foot_col) * col_angle * radius;
      if (std::fabs(dl) > reach) continue;
      double& t = s.thickness_m[static_cast<std::size_t>(j * w + ((ci % w) + w) % w)];
      const double before = t;
      t += rate * std::exp(-da * da / (2 * sigma * sigma)) * std::exp(-dl * dl / (2 * sigma * sigma)) * dt_s;
      if (before < map.coverage_threshold_m() && t >= map.coverage_threshold_m() && map.in_target(j))
        s.covered_target_area_m2 += map.texel_area_m2(j);
    }
  }
}

class GlazingTaskTest : public testing::HeritageTest {
 protected:
  // The cylinder, turning, with a glaze band from 40 % to 60 % of its height.
  static Scene scene() {
    Scene s = cylinder_scene();
    s.effects = s.effects.with(Effect::glaze_deposition);
    s.materials.push_back(Material{"glaze", MaterialKind::rigid, CookTorranceShading{}});
    s.vase->angular_velocity_rad_per_s = 2.0;
    GlazingTaskSpec g;
    g.glaze_material = "glaze";
    g.map_width = 64;
    g.map_height = 40;
    g.target_band_begin = 0.45;
    g.target_band_end = 0.55;
    g.target_distance_m = 0.0;
    g.time_limit_s = 100;
    g.completion_coverage_fraction = 0.99;
    s.glazing = g;
    s.tool.tip_radius_m = 0.02;  // a wide brush: sigma 10 mm over a 10 mm band
    return s;
  }
};

TEST_F(GlazingTaskTest, MetricsOnAnalyticMaps) {
  const Model model = build(scene());
  State state = make_state(model);
  const auto& map = *model.glaze_map();
  auto& t = state.glaze->thickness_m;
  auto metrics = [&] { return tasks::glazing_metrics(map, *state.glaze, *state.glazing, 0.0); };
  // Unglazed: wholly uneven, no coverage.
  EXPECT_DOUBLE_EQ(metrics().uneven_percent, 100.0);
  EXPECT_DOUBLE_EQ(metrics().coverage_fraction, 0.0);
  // Uniform: 0 % uneven, CV 0 (outside the band does not count).
  std::fill(t.begin(), t.end(), 1e-4);
  for (int i = 0; i < map.width(); ++i) t[static_cast<std::size_t>(i)] = 5e-4;  // row 0, outside the target
  auto m = metrics();
  EXPECT_DOUBLE_EQ(m.uneven_percent, 0.0);
  EXPECT_NEAR(m.cv, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.coverage_fraction, 1.0);
  EXPECT_NEAR(m.mean_thickness_m, 1e-4, 1e-18);
  // A cylinder's texels are equal in area: 1 texel in 8 at twice the thickness
  // (mean 1.125, deviations +0.875 and -0.125 against a tolerance of 0.28) is 12.5 % uneven.
  const int rows = map.target_row_end() - map.target_row_begin();
  int k = 0;
  for (int j = map.target_row_begin(); j < map.target_row_end(); ++j)
    for (int i = 0; i < map.width(); ++i, ++k) t[static_cast<std::size_t>(j * map.width() + i)] = k % 8 == 0 ? 2e-4 : 1e-4;
  ASSERT_EQ(rows * map.width() % 8, 0);
  m = metrics();
  EXPECT_NEAR(m.mean_thickness_m, 1.125e-4, 1e-16);
  EXPECT_NEAR(m.uneven_percent, 12.5, 1e-9);
  EXPECT_NEAR(m.cv, std::sqrt(0.125 * 0.875 * 0.875 + 0.875 * 0.125 * 0.125) / 1.125, 1e-12);
}

TEST_F(GlazingTaskTest, PerfectlyUniformPassIsZeroPercentUneven) {
  Scene never_done = scene();
  never_done.glazing->target_thickness_m = 1e-2;  // so that completion does not freeze the map mid-turn
  const Model model = build(never_done);
  State state = make_state(model);
  // Brush held on the surface at mid height for exactly five turns of the vase.
  const double period = 2 * M_PI / 2.0;
  const int ticks = static_cast<int>(std::lround(5 * period / 1e-3));
  for (int i = 0; i < ticks; ++i) step(model, state, sample({0.04, 0.05, 0.0}), 1e-3);
  const auto m = glazing_metrics(model, state);
  EXPECT_DOUBLE_EQ(m.uneven_percent, 0.0);
  EXPECT_LT(m.cv, 0.05);
  EXPECT_GT(m.mean_thickness_m, 0.0);
  // Holding the brush 3 sigma away deposits nothing.
  State away = make_state(model);
  for (int i = 0; i < 1000; ++i) step(model, away, sample({0.04 + 0.0061, 0.05, 0.0}), 1e-3);
  for (double t : away.glaze->thickness_m) EXPECT_EQ(t, 0.0);
}

TEST_F(GlazingTaskTest, UnevenDistanceGivesUnevenGlaze) {
  Scene never_done = scene();
  never_done.glazing->target_thickness_m = 1e-2;
  const Model model = build(never_done);
  State state = make_state(model);
  // Wobbling toward and away from the surface while the vase turns.
  for (int i = 0; i < 10000; ++i) {
    const double wobble = 0.003 * (0.5 + 0.5 * std::sin(i * 1e-3 * 7.0));
    step(model, state, sample({0.04 + wobble, 0.05, 0.0}), 1e-3);
  }
  const auto m = glazing_metrics(model, state);
  EXPECT_GT(m.uneven_percent, 5.0);
  EXPECT_GT(m.cv, 0.1);
}

TEST_F(GlazingTaskTest, DoneAtCoverageOrByTheParticipant) {
  const Model model = build(scene());
  State state = make_state(model);
  std::vector<Event> events;
  for (int i = 0; i < 20000 && !state.glazing->done; ++i) {
    step(model, state, sample({0.04, 0.05, 0.0}), 1e-3);
    events.insert(events.end(), state.events.begin(), state.events.end());
    state.events.clear();
  }
  ASSERT_TRUE(state.glazing->done);
  EXPECT_TRUE(state.glazing->completed);
  // The merged period that was open when the task ended is in the map.
  ASSERT_GT(model.scene().glazing->deposition_period_s, 1e-3);
  EXPECT_EQ(state.glaze->pending.amount_m, 0.0);
  EXPECT_EQ(state.glaze->pending.elapsed_s, 0.0);
  const auto m = glazing_metrics(model, state);
  EXPECT_GE(m.coverage_fraction, 0.99);
  EXPECT_DOUBLE_EQ(m.tct_s, state.time_s);
  int done = 0;
  for (const auto& e : events) done += e.kind == EventKind::task_done && e.index == glazing_task_index;
  EXPECT_EQ(done, 1);
  // The map is frozen once done.
  const auto before = state.glaze->thickness_m;
  for (int i = 0; i < 100; ++i) step(model, state, sample({0.04, 0.05, 0.0}), 1e-3);
  EXPECT_EQ(state.glaze->thickness_m, before);

  State quit = make_state(model);
  step(model, quit, sample({0.1, 0.05, 0.0}), 1e-3);
  step(model, quit, sample({0.1, 0.05, 0.0}, glm::dvec3(0.0), button_done), 1e-3);
  EXPECT_TRUE(quit.glazing->done);
  EXPECT_DOUBLE_EQ(glazing_metrics(model, quit).tct_s, 0.002);
}

// The factored deposition (a table per row and a running product instead of
// an exp per texel) lays the same glaze as an exp per texel, to rounding: on
// a vase with a shoulder and a neck, a fine map and a coarse one whose
// columns are far wider than the brush (the per-texel fallback).
TEST_F(GlazingTaskTest, FactoredDepositionMatchesAnExpPerTexel) {
  for (const int width : {128, 4}) {
    Scene s = scene();
    s.vase->profile = {{0.04, 0.0}, {0.04, 0.05}, {0.02, 0.06}, {0.02, 0.1}};
    s.glazing->map_width = width;
    s.glazing->deposition_period_s = 0;  // every step, as the reference
    s.tool.tip_radius_m = width == 4 ? 0.004 : 0.01;
    const Model model = build(s);
    const auto& surface = *model.vase_surface();
    const auto& map = *model.glaze_map();
    physics::GlazeState fast = physics::make_glaze_state(map), slow = physics::make_glaze_state(map);
    double angle = 0;
    for (int i = 0; i < 20000; ++i) {
      const double h = 0.045 + 0.03 * std::sin(i * 3e-4);
      const double r = (h < 0.05 ? 0.04 : 0.02) + 0.002 * (1 + std::sin(i * 1.3e-3));
      const glm::dvec3 brush{r * std::cos(i * 1e-3), h, r * std::sin(i * 1e-3)};
      angle = std::fmod(angle + 2e-3, 2 * M_PI);
      physics::glaze_deposit(surface, map, fast, brush, angle, 1e-3);
      reference_deposit(surface, map, slow, brush, angle, 1e-3);
    }
    double largest = 0, worst = 0;
    for (std::size_t k = 0; k < fast.thickness_m.size(); ++k) {
      largest = std::max(largest, slow.thickness_m[k]);
      worst = std::max(worst, std::fabs(fast.thickness_m[k] - slow.thickness_m[k]));
    }
    ASSERT_GT(largest, 0.0) << width;
    EXPECT_LT(worst, 1e-12 * largest) << width;
    EXPECT_NEAR(fast.covered_target_area_m2, slow.covered_target_area_m2, 1e-12 * map.target_area_m2()) << width;
  }
}

// Merging the deposits of a deposition period into one footprint at their
// centroid: a period no longer than the step is every step, to the bit; a
// longer one keeps the total and stays close to every step. The path: the
// brush circles against the turning vase, so the foot point moves 0.04 mm a
// tick around it (0.3 mm a period of 8 ms) against a footprint sigma of 5 mm.
TEST_F(GlazingTaskTest, MergedDepositionKeepsTheTotalAndStaysCloseToEveryStep) {
  auto run = [&](double period_s, int ticks, bool flush) {
    Scene s = scene();
    s.glazing->map_width = 128;
    s.glazing->deposition_period_s = period_s;
    s.tool.tip_radius_m = 0.01;
    const Model model = build(s);
    const auto& surface = *model.vase_surface();
    const auto& map = *model.glaze_map();
    physics::GlazeState g = physics::make_glaze_state(map);
    double angle = 0;
    for (int i = 0; i < ticks; ++i) {
      const double h = 0.05 + 0.02 * std::sin(i * 3e-4);
      const double r = 0.04 + 0.002 * (1 + std::sin(i * 1.3e-3));  // 0 to 4 mm off the surface
      const glm::dvec3 brush{r * std::cos(i * 1e-3), h, r * std::sin(i * 1e-3)};
      angle = std::fmod(angle + 2e-3, 2 * M_PI);
      physics::glaze_deposit(surface, map, g, brush, angle, 1e-3);
    }
    if (flush) physics::glaze_flush(surface, map, g);
    double total = 0;  // the glaze's volume [m^3]
    for (int j = 0; j < map.height(); ++j)
      for (int i = 0; i < map.width(); ++i) total += g.thickness_m[static_cast<std::size_t>(j * map.width() + i)] * map.texel_area_m2(j);
    return std::make_pair(g, total);
  };
  constexpr int kTicks = 20003;  // not a whole number of periods: the last one is flushed
  const auto [every, every_total] = run(0.0, kTicks, false);
  const auto [same, same_total] = run(1e-3, kTicks, false);
  EXPECT_EQ(same.thickness_m, every.thickness_m);  // the period is the step: no merging
  EXPECT_EQ(same.covered_target_area_m2, every.covered_target_area_m2);

  const auto [open, open_total] = run(0.008, kTicks, false);
  EXPECT_GT(open.pending.amount_m, 0.0);  // 3 ticks of the last period are not in the map yet
  const auto [merged, merged_total] = run(0.008, kTicks, true);
  EXPECT_EQ(merged.pending.amount_m, 0.0);
  EXPECT_LT(open_total, merged_total);
  // The same volume, but for where the 3-sigma cut falls.
  ASSERT_GT(every_total, 0.0);
  EXPECT_NEAR(merged_total, every_total, 1e-4 * every_total);
  double largest = 0, worst = 0;
  for (std::size_t k = 0; k < every.thickness_m.size(); ++k) {
    largest = std::max(largest, every.thickness_m[k]);
    worst = std::max(worst, std::fabs(merged.thickness_m[k] - every.thickness_m[k]));
  }
  EXPECT_LT(worst, 1e-3 * largest);
  // A coarse period is visibly different: the check above can fail.
  const auto [coarse, coarse_total] = run(0.1, kTicks, true);
  double coarse_worst = 0;
  for (std::size_t k = 0; k < every.thickness_m.size(); ++k)
    coarse_worst = std::max(coarse_worst, std::fabs(coarse.thickness_m[k] - every.thickness_m[k]));
  EXPECT_GT(coarse_worst, 1e-3 * largest);
}

// A step as long as the period or longer (a servo overrun) deposits at once,
// and first puts in what shorter steps left open.
TEST_F(GlazingTaskTest, ALongStepPutsTheOpenPeriodInFirst) {
  Scene s = scene();
  s.glazing->target_thickness_m = 1e-2;  // never done
  const Model model = build(s);
  const auto& surface = *model.vase_surface();
  const auto& map = *model.glaze_map();
  ASSERT_DOUBLE_EQ(map.task().deposition_period_s, 0.008);
  physics::GlazeState g = physics::make_glaze_state(map);
  const glm::dvec3 brush{0.04, 0.05, 0.0};
  for (int i = 0; i < 3; ++i) physics::glaze_deposit(surface, map, g, brush, 0.01 * i, 1e-3);
  ASSERT_GT(g.pending.amount_m, 0.0);
  double before = 0;
  for (double t : g.thickness_m) before += t;
  EXPECT_EQ(before, 0.0);
  physics::glaze_deposit(surface, map, g, brush, 0.03, 0.02);
  EXPECT_EQ(g.pending.amount_m, 0.0);
  EXPECT_EQ(g.pending.elapsed_s, 0.0);
  // In the map: the three short steps' glaze and the long step's, as deposited every step.
  physics::GlazeState every = physics::make_glaze_state(map);
  Scene e = s;
  e.glazing->deposition_period_s = 0;
  const Model every_model = build(e);
  for (int i = 0; i < 3; ++i) physics::glaze_deposit(surface, *every_model.glaze_map(), every, brush, 0.01 * i, 1e-3);
  physics::glaze_deposit(surface, *every_model.glaze_map(), every, brush, 0.03, 0.02);
  double merged_sum = 0, every_sum = 0;
  for (double t : g.thickness_m) merged_sum += t;
  for (double t : every.thickness_m) every_sum += t;
  ASSERT_GT(every_sum, 0.0);
  EXPECT_NEAR(merged_sum, every_sum, 1e-3 * every_sum);
}

}  // namespace
}  // namespace heritage::engine
