// The CPU reference models on their own: the guards hold at and just past
// the edges of their domains, each model respects its analytic bound, and
// the Kajiya-Kay highlight moves along the threads while Blinn-Phong's does
// not (the seed's visual claim, on the CPU).
#include <cmath>
#include <limits>
#include <random>

#include "engine/render/brdf_reference.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::render {
namespace {

class BrdfReferenceTest : public heritage::testing::HeritageTest {};

bool finite(const glm::vec3& c) { return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b); }

TEST_F(BrdfReferenceTest, SinFromCosIsZeroNotNanJustOutsideUnitRange) {
  const float above = std::nextafter(1.0f, 2.0f);
  EXPECT_EQ(brdf::sin_from_cos(above), 0.0f);
  EXPECT_EQ(brdf::sin_from_cos(-above), 0.0f);
  EXPECT_EQ(brdf::sin_from_cos(1.0f), 0.0f);
  EXPECT_EQ(brdf::sin_from_cos(0.0f), 1.0f);
  // The unguarded form is NaN there: the guard is doing work.
  EXPECT_TRUE(std::isnan(std::sqrt(1.0f - above * above)));
}

TEST_F(BrdfReferenceTest, ZeroLengthTangentFallsBackToAnOrthogonalUnitVector) {
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, -0.4f, 0.8f));
  // Map code cancelled to zero, and a geometric tangent parallel to n: the
  // frame's fallback tangent, at some length (the shading divides by it).
  const glm::vec3 t = brdf::thread_tangent(n, n, brdf::decode_thread_tangent(glm::vec2(0.0f)));
  ASSERT_GT(glm::dot(t, t), 0.0f);
  EXPECT_NEAR(glm::length(glm::normalize(t) - brdf::any_orthogonal(n)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(glm::normalize(t), n), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(brdf::any_orthogonal(n)), 1.0f, 1e-6f);
  // Shading with it equals shading with the unit fallback tangent.
  const glm::vec3 l = glm::normalize(glm::vec3(0.2f, 0.5f, 0.8f)), v = glm::normalize(glm::vec3(-0.3f, 0.1f, 0.9f));
  const brdf::KajiyaKay kk;
  const glm::vec3 shaded = brdf::shade_kajiya_kay(n, v, l, t, kk, 1.0f, glm::vec3(1.0f));
  const glm::vec3 unit = brdf::shade_kajiya_kay(n, v, l, brdf::any_orthogonal(n), kk, 1.0f, glm::vec3(1.0f));
  EXPECT_NEAR(glm::length(shaded - unit), 0.0f, 1e-5f);
  // Crossing threads (t and t + 90 deg) filter to a zero code.
  const glm::vec2 crossed = 0.5f * (brdf::encode_thread_tangent(0.0f) + brdf::encode_thread_tangent(1.5707963f));
  EXPECT_LT(glm::length(crossed), 1e-6f);
  // A thread and its reverse are the same line and encode identically.
  const glm::vec2 a = brdf::encode_thread_tangent(0.4f), b = brdf::encode_thread_tangent(0.4f + 3.14159265f);
  EXPECT_NEAR(glm::length(a - b), 0.0f, 1e-6f);
}

TEST_F(BrdfReferenceTest, CookTorranceFiniteAndBoundedEverywhere) {
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0.0f, 1.0f);
  auto unit = [&] { return glm::normalize(glm::vec3(g(rng), g(rng), g(rng))); };
  const glm::vec3 light(1.0f), sky(1.6f, 1.65f, 1.75f), ground(0.03f);
  for (float r : {0.0f, 0.045f, 0.3f, 1.0f}) {
    brdf::CookTorrance m;
    m.perceptual_roughness = r;
    m.albedo = glm::vec3(0.9f);
    const float bound = brdf::cook_torrance_bound(m, 0.9f, 1.0f, 1.75f);
    for (int i = 0; i < 20000; ++i) {
      const glm::vec3 n = unit(), v = unit(), l = unit();
      const glm::vec3 c = brdf::shade_cook_torrance(n, v, l, m, m.albedo, light, sky, ground);
      ASSERT_TRUE(finite(c)) << "r " << r;
      ASSERT_LE(std::max({c.r, c.g, c.b}), bound * (1.0f + 1e-5f)) << "r " << r;
      ASSERT_GE(std::min({c.r, c.g, c.b}), 0.0f);
    }
    // Degenerate: l = -v (no half vector), grazing view, exactly normal light.
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    EXPECT_TRUE(finite(brdf::shade_cook_torrance(n, glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0), m, m.albedo, light, sky, ground)));
    EXPECT_TRUE(finite(brdf::shade_cook_torrance(n, glm::vec3(0, 1, 0), n, m, m.albedo, light, sky, ground)));
    EXPECT_TRUE(finite(brdf::shade_cook_torrance(n, n, n, m, m.albedo, light, sky, ground)));
  }
}

// Eq. (1) in textbook form, in double precision and independent of the
// folded terms: the light times (Lambertian body through 1 - F, plus the
// specular D F G / (4 n.l n.v) times pi, both times n.l, plus k_a on the
// body), plus the environment's Fresnel-weighted mirror image blurred by
// 1 - min(r, 1). GGX D, height-correlated Smith G, Schlick F.
glm::dvec3 cook_torrance_textbook(const glm::dvec3& n, const glm::dvec3& v, const glm::dvec3& l,
                                  const brdf::CookTorrance& m, const glm::dvec3& light, const glm::dvec3& sky,
                                  const glm::dvec3& ground) {
  const double pi = 3.14159265358979323846;
  const double r = std::max(static_cast<double>(m.perceptual_roughness), 0.045), a = r * r, a2 = a * a;
  const glm::dvec3 h = glm::normalize(l + v);
  const double nl = glm::dot(n, l), nv = glm::dot(n, v), nh = glm::dot(n, h), vh = glm::dot(v, h);
  const double d = a2 / (pi * std::pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));
  const double g = 2.0 * nl * nv / (nv * std::sqrt(a2 + (1.0 - a2) * nl * nl) + nl * std::sqrt(a2 + (1.0 - a2) * nv * nv));
  const glm::dvec3 f0(m.f0), albedo(m.albedo);
  const glm::dvec3 f = f0 + (1.0 - f0) * std::pow(1.0 - vh, 5.0);
  const glm::dvec3 f_env = f0 + (1.0 - f0) * std::pow(1.0 - nv, 5.0);
  const glm::dvec3 reflected = glm::reflect(-v, n);
  const glm::dvec3 env = glm::mix(ground, sky, std::clamp(0.5 + reflected.y, 0.0, 1.0)) * (1.0 - std::min(r, 1.0));
  const glm::dvec3 specular = d * f * g / (4.0 * nl * nv);
  return light * ((albedo * (1.0 - f) + pi * specular) * nl + static_cast<double>(m.k_a) * albedo) + f_env * env;
}

TEST_F(BrdfReferenceTest, CookTorranceMatchesEquation1InTextbookForm) {
  // Away from grazing (where the reference's n.v offset and the fp32 |n x h|
  // form are meant to differ) the folded reference is Eq. (1) to fp32.
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.0f, 1.0f);
  const glm::vec3 light(0.8f, 0.78f, 0.74f), sky(1.6f, 1.65f, 1.75f), ground(0.03f, 0.025f, 0.02f);
  int checked = 0;
  for (float r : {0.1f, 0.3f, 0.7f, 1.0f}) {
    brdf::CookTorrance m;
    m.perceptual_roughness = r;
    m.albedo = glm::vec3(0.86f, 0.5f, 0.2f);
    m.f0 = glm::vec3(0.04f, 0.05f, 0.5f);  // coloured, as a metal's would be: each channel on its own
    m.k_a = 0.09f;
    for (int i = 0; i < 5000; ++i) {
      const glm::vec3 n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
      const glm::vec3 v = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
      const glm::vec3 l = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
      if (glm::dot(n, v) < 0.2f || glm::dot(n, l) < 0.2f) continue;
      const glm::vec3 got = brdf::shade_cook_torrance(n, v, l, m, m.albedo, light, sky, ground);
      const glm::dvec3 want = cook_torrance_textbook(n, v, l, m, light, sky, ground);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], want[c], 2e-4 * want[c] + 1e-6) << "r " << r << " channel " << c;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST_F(BrdfReferenceTest, KajiyaKayMatchesEquation2AndItsBound) {
  // With the light above the terminator the shaded value is Eq. (2) exactly.
  brdf::KajiyaKay m;
  m.color = glm::vec3(1.0f);
  m.specular_color = glm::vec3(1.0f);
  const glm::vec3 n(0.0f, 0.0f, 1.0f), t(1.0f, 0.0f, 0.0f);
  const glm::vec3 l = glm::normalize(glm::vec3(0.3f, 0.2f, 0.9f)), v = glm::normalize(glm::vec3(-0.5f, 0.1f, 0.8f));
  const glm::vec3 h = glm::normalize(l + v);
  const float expected = brdf::kajiya_kay_intensity(m.k_a, m.k_d, m.k_s, m.p, glm::dot(t, l), glm::dot(t, h));
  const glm::vec3 c = brdf::shade_kajiya_kay(n, v, l, t, m, 1.0f, glm::vec3(1.0f));
  EXPECT_NEAR(c.r, expected, 1e-5f);
  // Bound k_a + k_d + k_s, reached only with T perpendicular to L and H.
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    const glm::vec3 nn = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const glm::vec3 vv = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const glm::vec3 ll = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const glm::vec3 tt = brdf::thread_tangent(nn, glm::vec3(g(rng), g(rng), g(rng)), glm::vec2(1.0f, 0.0f));
    const glm::vec3 s = brdf::shade_kajiya_kay(nn, vv, ll, tt, m, 1.0f, glm::vec3(1.0f));
    ASSERT_TRUE(finite(s));
    ASSERT_LE(s.r, (m.k_a + m.k_d + m.k_s) * (1.0f + 1e-6f));
  }
}

// Where the highlight of a flat patch sits, seen from a camera height_m above
// its centre, under a light at the given azimuth (elevation 70 deg). Returns
// the intensity-weighted centroid [m] of the specular-only image's top 2 %
// over a disc, so the patch's outline does not bias the centroid.
glm::vec2 highlight_centroid(bool kajiya_kay, float thread_angle_rad, float light_azimuth_rad) {
  const float elevation = 70.0f * 3.14159265f / 180.0f;
  const glm::vec3 l(std::cos(elevation) * std::cos(light_azimuth_rad), std::cos(elevation) * std::sin(light_azimuth_rad),
                    std::sin(elevation));
  const glm::vec3 camera(0.0f, 0.0f, 0.15f), n(0.0f, 0.0f, 1.0f);
  const glm::vec3 t(std::cos(thread_angle_rad), std::sin(thread_angle_rad), 0.0f);
  brdf::KajiyaKay kk;
  kk.k_a = kk.k_d = 0.0f;
  kk.k_s = 1.0f;
  kk.p = 80.0f;
  brdf::BlinnPhong bp;
  bp.k_a = bp.k_d = 0.0f;
  bp.k_s = 1.0f;
  bp.shininess = 80.0f;
  constexpr int kGrid = 201;
  constexpr float kHalf_m = 0.1f;
  std::vector<float> values;
  std::vector<glm::vec2> points;
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      const glm::vec2 p(kHalf_m * (2.0f * i / (kGrid - 1) - 1.0f), kHalf_m * (2.0f * j / (kGrid - 1) - 1.0f));
      if (glm::length(p) > kHalf_m) continue;
      const glm::vec3 v = glm::normalize(camera - glm::vec3(p, 0.0f));
      const float s = kajiya_kay ? brdf::shade_kajiya_kay(n, v, l, t, kk, 1.0f, glm::vec3(1.0f)).r
                                 : brdf::shade_blinn_phong(n, v, l, bp, glm::vec3(1.0f), glm::vec3(1.0f)).r;
      values.push_back(s);
      points.push_back(p);
    }
  }
  std::vector<float> sorted = values;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() * 98 / 100), sorted.end());
  const float threshold = sorted[sorted.size() * 98 / 100];
  glm::vec2 sum(0.0f);
  float weight = 0.0f;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (values[k] < threshold) continue;
    sum += values[k] * points[k];
    weight += values[k];
  }
  return sum / weight;
}

TEST_F(BrdfReferenceTest, KajiyaKayHighlightMovesAlongThreadsBlinnPhongDoesNot) {
  for (float thread_deg : {0.0f, 60.0f}) {
    const float th = thread_deg * 3.14159265f / 180.0f;
    const glm::vec2 t(std::cos(th), std::sin(th));
    const glm::vec2 kk_move = highlight_centroid(true, th, 0.0f) - highlight_centroid(true, th, 1.2f);
    const glm::vec2 bp_move = highlight_centroid(false, th, 0.0f) - highlight_centroid(false, th, 1.2f);
    const float kk_along = std::abs(glm::dot(glm::normalize(kk_move), t));
    RecordProperty("kk_along_" + std::to_string(static_cast<int>(thread_deg)), std::to_string(kk_along));
    EXPECT_GT(kk_along, 0.95f) << "thread " << thread_deg << " deg, KK moved " << kk_move.x << "," << kk_move.y;
    EXPECT_GT(glm::length(kk_move), 0.01f);
    // Blinn-Phong's highlight ignores the threads: it moves the same way for both.
    const glm::vec2 bp_ref = highlight_centroid(false, 0.0f, 0.0f) - highlight_centroid(false, 0.0f, 1.2f);
    EXPECT_LT(glm::length(bp_move - bp_ref), 1e-6f);
  }
}

}  // namespace
}  // namespace heritage::render
