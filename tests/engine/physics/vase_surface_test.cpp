// The vase's geometry: inside test, closest points, continuous-collision hits
// against the analytic cylinder, and the profile curve's convergence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/physics/vase_surface.hpp"
#include "tests/engine/physics/test_scenes.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine::physics {
namespace {

using testing_scenes::cylinder_scene;

class VaseSurfaceTest : public testing::HeritageTest {};

TEST_F(VaseSurfaceTest, CylinderInsideAndClosest) {
  const VaseSurface s = VaseSurface::build(*cylinder_scene().vase);
  EXPECT_TRUE(s.inside({0.03, 0.05}));
  EXPECT_TRUE(s.inside({-0.03, 0.05}));  // behind the axis, in a proxy's own frame
  EXPECT_FALSE(s.inside({0.05, 0.05}));
  EXPECT_FALSE(s.inside({0.03, 0.11}));
  EXPECT_FALSE(s.inside({0.03, -0.01}));
  const auto c = s.closest_global({0.05, 0.05});
  EXPECT_NEAR(c.distance_m, 0.01, 1e-15);
  EXPECT_TRUE(s.is_side_edge(c.edge));
  const auto lid = s.closest_global({0.01, 0.12});
  EXPECT_EQ(lid.edge, s.edge_count() - 1);
  EXPECT_NEAR(lid.distance_m, 0.02, 1e-15);
  EXPECT_DOUBLE_EQ(s.side_length_m(), 0.1);
  EXPECT_NEAR(s.side_point_at_arc(0.025).y, 0.025, 1e-15);
}

TEST_F(VaseSurfaceTest, FirstHitIsTheEntryPoint) {
  const VaseSurface s = VaseSurface::build(*cylinder_scene().vase);
  const auto through = s.first_hit({0.1, 0.05, 0}, {-0.1, 0.05, 0});
  ASSERT_TRUE(through.has_value());
  EXPECT_NEAR(through->point_m.x, 0.04, 1e-12);
  EXPECT_NEAR(through->t, 0.3, 1e-12);
  EXPECT_TRUE(s.is_side_edge(through->edge));
  // Oblique, off the axis: entry where x^2 + z^2 = r^2 first.
  const auto oblique = s.first_hit({0.1, 0.05, 0.02}, {-0.1, 0.05, 0.02});
  ASSERT_TRUE(oblique.has_value());
  EXPECT_NEAR(std::hypot(oblique->point_m.x, oblique->point_m.z), 0.04, 1e-12);
  EXPECT_GT(oblique->point_m.x, 0);
  const auto down = s.first_hit({0.01, 0.2, 0.0}, {0.01, 0.05, 0.0});
  ASSERT_TRUE(down.has_value());
  EXPECT_EQ(down->edge, s.edge_count() - 1);
  EXPECT_NEAR(down->point_m.y, 0.1, 1e-12);
  EXPECT_FALSE(s.first_hit({0.1, 0.05, 0.05}, {-0.1, 0.05, 0.05}).has_value());  // passes beside it
  EXPECT_FALSE(s.first_hit({0.05, 0.0, 0.0}, {0.05, 0.1, 0.0}).has_value());     // slides along outside
  EXPECT_FALSE(s.first_hit({0.0, 0.2, 0.0}, {0.0, 0.11, 0.0}).has_value());      // stops above the lid
}

TEST_F(VaseSurfaceTest, SmoothProfileInterpolatesAndConverges) {
  Scene scene = cylinder_scene();
  scene.vase->profile = {{0.025, 0.0}, {0.040, 0.025}, {0.045, 0.050}, {0.038, 0.075}, {0.020, 0.095}, {0.024, 0.12}};
  scene.vase->interpolation = ProfileInterpolation::smooth;
  for (const auto& p : scene.vase->profile) EXPECT_NEAR(profile_radius_m(*scene.vase, p.height_m), p.radius_m, 1e-15);
  // Monotone cubic: no overshoot between control points.
  for (double h = 0; h <= 0.12; h += 1e-4) {
    EXPECT_LE(profile_radius_m(*scene.vase, h), 0.045 + 1e-15);
    EXPECT_GE(profile_radius_m(*scene.vase, h), 0.020 - 1e-15);
  }
  auto max_error = [&](int samples) {
    scene.vase->profile_samples = samples;
    const VaseSurface s = VaseSurface::build(*scene.vase);
    double e = 0;
    for (double h = 0.0005; h < 0.12; h += 0.0005) e = std::max(e, std::fabs(s.radius_at(h) - profile_radius_m(*scene.vase, h)));
    return e;
  };
  const double e16 = max_error(16), e64 = max_error(64), e256 = max_error(256);
  EXPECT_LT(e64, e16 / 4);  // second order: about 16x per 4x samples
  EXPECT_LT(e256, e64 / 4);
}

// radius_at and side_point_at_arc find their segment from a bucket table; it
// must be the segment a binary search finds, at every vertex (exactly on the
// boundary between two segments), just beside one, and in between, for a
// smooth profile (equal heights) and a linear one with corners (unequal).
TEST_F(VaseSurfaceTest, ProfileLookupsFindTheSegmentABinarySearchFinds) {
  for (const auto interpolation : {ProfileInterpolation::smooth, ProfileInterpolation::linear}) {
    Scene scene = cylinder_scene();
    scene.vase->profile = {{0.025, 0.0},   {0.040, 0.025}, {0.045, 0.050}, {0.038, 0.0751},
                           {0.020, 0.095}, {0.018, 0.1051}, {0.024, 0.12}};
    scene.vase->interpolation = interpolation;
    scene.vase->profile_samples = 37;
    const VaseSurface s = VaseSurface::build(*scene.vase);
    const auto& bd = s.boundary();
    std::vector<double> arcs{0.0};
    for (std::size_t k = 2; k + 1 < bd.size(); ++k) arcs.push_back(arcs.back() + std::hypot(bd[k].x - bd[k - 1].x, bd[k].y - bd[k - 1].y));
    auto radius_reference = [&](double h) {
      const std::size_t first = 1, last = bd.size() - 2;
      if (h <= bd[first].y) return bd[first].x;
      if (h >= bd[last].y) return bd[last].x;
      std::size_t lo = first, hi = last;
      while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        (bd[mid].y <= h ? lo : hi) = mid;
      }
      return bd[lo].x + (bd[hi].x - bd[lo].x) * (h - bd[lo].y) / (bd[hi].y - bd[lo].y);
    };
    auto point_reference = [&](double arc) {
      if (arc <= 0) return bd[1];
      if (arc >= arcs.back()) return bd[bd.size() - 2];
      const std::size_t k = static_cast<std::size_t>(std::upper_bound(arcs.begin(), arcs.end(), arc) - arcs.begin()) - 1;
      const double len = arcs[k + 1] - arcs[k];
      return bd[k + 1] + (len > 0 ? (arc - arcs[k]) / len : 0.0) * (bd[k + 2] - bd[k + 1]);
    };
    std::vector<double> heights, lengths;
    for (std::size_t k = 1; k + 1 < bd.size(); ++k)
      for (double x : {bd[k].y, std::nextafter(bd[k].y, -1.0), std::nextafter(bd[k].y, 1.0)}) heights.push_back(x);
    for (double a : arcs)
      for (double x : {a, std::nextafter(a, -1.0), std::nextafter(a, 1.0)}) lengths.push_back(x);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.01, 0.13);
    for (int i = 0; i < 20000; ++i) {
      heights.push_back(u(rng));
      lengths.push_back(u(rng) * s.side_length_m() / 0.12);
    }
    for (double h : heights) ASSERT_EQ(s.radius_at(h), radius_reference(h)) << h;
    for (double a : lengths) {
      const glm::dvec2 p = s.side_point_at_arc(a), q = point_reference(a);
      ASSERT_EQ(p.x, q.x) << a;
      ASSERT_EQ(p.y, q.y) << a;
    }
  }
}

}  // namespace
}  // namespace heritage::engine::physics
