// GPU against CPU: each shading model runs in the probe pass on a dense sweep
// of n.l, n.v, n.h, T.L and T.H (exactly 0, exactly 1, just outside [-1, 1]
// after rounding, degenerate half vectors and tangents, and random
// directions). Float readback must match brdf_reference.hpp within the
// measured fp32 residual, with no NaN, no Inf and nothing above the model's
// analytic bound; 8-bit sRGB readback must match within 2/255 per channel.
#include <cmath>
#include <cstdio>
#include <random>

#include "engine/render/brdf_probe.hpp"
#include "tests/engine/render/gl_test.hpp"

namespace heritage::render {
namespace {

class GpuVsCpuTest : public testing::GlTest {};

glm::vec3 from_angles(float cos_theta, float phi) {
  const float s = brdf::sin_from_cos(cos_theta);
  return {s * std::cos(phi), s * std::sin(phi), cos_theta};
}

std::vector<ProbeInput> sweep() {
  std::vector<ProbeInput> out;
  const glm::vec3 z(0.0f, 0.0f, 1.0f);
  // Structured: cosines from -1 to 1 including exactly 0 and 1, tangent along x.
  const float cosines[] = {-1.0f, -0.5f, -1e-3f, 0.0f, 1e-3f, 0.1f, 0.3f, 0.5f, 0.7f, 0.9f, 0.99f, 0.9999f, 1.0f};
  const float phis[] = {0.0f, 0.7853982f, 1.5707964f, 3.1415927f, 4.5f};
  for (float cl : cosines)
    for (float cv : cosines)
      for (float phi : phis) {
        ProbeInput in;
        in.n = z;
        in.l = from_angles(cl, 0.0f);
        in.v = from_angles(cv, phi);
        out.push_back(in);
      }
  // Thread sweeps: T.L and T.H from -1 to 1 (tangent in the plane).
  for (int i = 0; i <= 64; ++i) {
    const float a = 3.1415927f * static_cast<float>(i) / 64.0f;
    for (float elevation : {0.0f, 0.3f, 1.0f, 1.5707964f}) {
      ProbeInput in;
      in.l = glm::vec3(std::cos(a) * std::cos(elevation), std::sin(a) * std::cos(elevation), std::sin(elevation));
      in.v = glm::vec3(std::cos(a), -std::sin(a), 0.2f);
      in.v = glm::normalize(in.v);
      out.push_back(in);
      ProbeInput mirror = in;
      mirror.v = glm::normalize(glm::vec3(-in.l.x, -in.l.y, in.l.z) + glm::vec3(0.0f, 0.0f, 0.0f));
      out.push_back(mirror);
    }
  }
  // Just outside the unit range after rounding: vectors one ulp too long.
  const float up = std::nextafter(1.0f, 2.0f);
  {
    ProbeInput in;
    in.n = glm::vec3(0.0f, 0.0f, up);
    in.l = glm::vec3(0.0f, 0.0f, up);
    in.v = glm::vec3(0.0f, 0.0f, up);
    out.push_back(in);
    in.tangent = glm::vec3(up, 0.0f, 0.0f);
    in.l = glm::vec3(up, 0.0f, 0.0f);
    out.push_back(in);
    in.v = glm::vec3(up, 0.0f, 0.0f);
    out.push_back(in);
    in.l = glm::vec3(-up, 0.0f, 0.0f);
    in.v = glm::vec3(-up, 0.0f, 0.0f);
    out.push_back(in);
  }
  // Degenerate: l = -v (zero half vector), grazing view (n.v = 0), tangent
  // parallel to n, zero-length map code (crossing threads).
  {
    ProbeInput in;
    in.l = glm::normalize(glm::vec3(0.3f, 0.1f, 0.9f));
    in.v = -in.l;
    out.push_back(in);
    in.v = glm::vec3(1.0f, 0.0f, 0.0f);
    out.push_back(in);
    in.tangent = in.n;
    out.push_back(in);
    in.code = glm::vec2(0.0f);
    out.push_back(in);
    in.tangent = glm::vec3(0.0f);
    out.push_back(in);
  }
  // Random directions, normals and thread angles, with random shade.
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto unit = [&] { return glm::normalize(glm::vec3(g(rng), g(rng), g(rng))); };
  while (out.size() < 128 * 64) {
    ProbeInput in;
    in.n = unit();
    in.v = unit();
    in.l = unit();
    in.tangent = unit();
    in.code = brdf::encode_thread_tangent(6.2831853f * u(rng));
    in.shade = u(rng);
    out.push_back(in);
  }
  // Glaze thickness (read by the glaze variants only): none, thin, exactly a
  // full layer, past it, negative (filtering overshoot) and random, in turn.
  const float thickness[] = {0.0f, 2.5e-5f, 1e-4f, 3e-4f, -1e-5f};
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i].glaze_thickness_m = i % 6 < 5 ? thickness[i % 6] : 1.2e-4f * u(rng);
  return out;
}

float bound_of(const MaterialShading& m, const LightSetup& light, const brdf::GlazeLayer* glaze = nullptr);

brdf::GlazeLayer test_glaze() {
  brdf::CookTorrance g;
  g.albedo = glm::vec3(0.05f, 0.09f, 0.45f);
  g.f0 = glm::vec3(0.05f);
  g.perceptual_roughness = 0.08f;
  return glaze_layer_from(g, 1e-4f);
}

float bound_of(const MaterialShading& m, const LightSetup& light, const brdf::GlazeLayer* glaze) {
  // Under a glaze every parameter lies between the body's and a full
  // layer's, and each bound is monotone in each: the larger end bounds it.
  if (glaze) {
    if (const auto* ct = std::get_if<brdf::CookTorrance>(&m)) {
      brdf::CookTorrance full = brdf::glazed(*ct, *glaze, 1.0f);
      full.albedo = brdf::glazed_albedo(ct->albedo, *glaze, 1.0f);
      return std::max(bound_of(m, light), bound_of(full, light));
    }
    const auto& bp = std::get<brdf::BlinnPhong>(m);
    return std::max(bound_of(m, light), bound_of(brdf::glazed(bp, glm::vec3(1.0f), *glaze, 1.0f), light));
  }
  const float lmax = std::max({light.color.r, light.color.g, light.color.b});
  if (const auto* ct = std::get_if<brdf::CookTorrance>(&m))
    return brdf::cook_torrance_bound(*ct, std::max({ct->albedo.r, ct->albedo.g, ct->albedo.b}), lmax,
                                     std::max({light.env_sky.r, light.env_sky.g, light.env_sky.b,
                                               light.env_ground.r, light.env_ground.g, light.env_ground.b}));
  if (const auto* kk = std::get_if<brdf::KajiyaKay>(&m)) {
    const float c = std::max({kk->color.r, kk->color.g, kk->color.b});
    const float s = std::max({kk->specular_color.r, kk->specular_color.g, kk->specular_color.b});
    return lmax * (c * (kk->k_a + kk->k_d) + s * kk->k_s);
  }
  const auto& bp = std::get<brdf::BlinnPhong>(m);
  const float c = std::max({bp.color.r, bp.color.g, bp.color.b});
  const float s = std::max({bp.specular_color.r, bp.specular_color.g, bp.specular_color.b});
  return lmax * (c * (bp.k_a + bp.k_d) + s * bp.k_s);
}

std::vector<std::pair<std::string, MaterialShading>> materials() {
  std::vector<std::pair<std::string, MaterialShading>> out;
  for (float r : {0.0f, 0.045f, 0.3f, 1.0f}) {
    brdf::CookTorrance ct;
    ct.albedo = glm::vec3(0.85f, 0.87f, 0.9f);
    ct.f0 = glm::vec3(0.04f);
    ct.perceptual_roughness = r;
    out.emplace_back("cook_torrance r=" + std::to_string(r), ct);
  }
  for (float p : {1.0f, 8.0f, 80.0f}) {
    brdf::KajiyaKay kk;
    kk.color = glm::vec3(0.7f, 0.1f, 0.15f);
    kk.specular_color = glm::vec3(1.0f, 0.9f, 0.9f);
    kk.p = p;
    out.emplace_back("kajiya_kay p=" + std::to_string(p), kk);
  }
  for (float s : {1.0f, 16.0f, 128.0f}) {
    brdf::BlinnPhong bp;
    bp.color = glm::vec3(0.7f, 0.1f, 0.15f);
    bp.shininess = s;
    out.emplace_back("blinn_phong s=" + std::to_string(s), bp);
  }
  return out;
}

// Every material, and the Cook-Torrance and Blinn-Phong ones again under the
// glaze layer (named "+glaze"), at a body roughness/shininess the glaze
// differs from.
std::vector<std::pair<std::string, MaterialShading>> glazed_and_bare(
    std::vector<std::pair<std::string, MaterialShading>> in) {
  std::vector<std::pair<std::string, MaterialShading>> out = in;
  for (const auto& [name, m] : in)
    if (model_of(m) != ShadingModel::kajiya_kay) out.emplace_back(name + "+glaze", m);
  return out;
}

LightSetup test_light() {
  LightSetup light;
  light.color = glm::vec3(1.0f, 0.95f, 0.9f);
  light.env_sky = glm::vec3(1.5f, 1.6f, 1.7f);
  light.env_ground = glm::vec3(0.05f);
  return light;
}

TEST_F(GpuVsCpuTest, FloatFramebufferMatchesReferenceWithinMeasuredResidual) {
  ShaderCache cache;
  const std::vector<ProbeInput> inputs = sweep();
  const LightSetup light = test_light();
  const brdf::GlazeLayer glaze_layer = test_glaze();
  for (const auto& [name, shading] : glazed_and_bare(materials())) {
    const brdf::GlazeLayer* glaze = name.find("+glaze") != std::string::npos ? &glaze_layer : nullptr;
    auto gpu = run_probe(cache, shading, light, inputs, 128, /*linear_output=*/true, glaze);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message();
    const float bound = bound_of(shading, light, glaze);
    double worst = 0.0;
    std::size_t worst_at = 0;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const glm::vec3 ref = reference_probe(shading, light, inputs[i], glaze);
      const glm::vec3 got = (*gpu)[i];
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(std::isfinite(got[c])) << name << " input " << i;
        ASSERT_GE(got[c], 0.0f) << name << " input " << i;
        ASSERT_LE(got[c], bound * (1.0f + 1e-5f)) << name << " input " << i;
        // Relative to the larger of the value and 1: fp32 pow/exp2 on the GPU
        // differ from libm by a few ulps, which peaks scale up.
        const double err = std::abs(got[c] - ref[c]) / std::max(1.0f, std::abs(ref[c]));
        if (err > worst) {
          worst = err;
          worst_at = i;
        }
      }
    }
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", worst);
    RecordProperty(name, text);
    // Worst residual measured on llvmpipe (Mesa 22.3): 6.2e-6 (Blinn-Phong,
    // s = 128); asserted at 10x.
    EXPECT_LT(worst, 6e-5) << name << " worst at input " << worst_at;
  }
}

TEST_F(GpuVsCpuTest, EightBitSrgbMatchesWithinTwoCodes) {
  ShaderCache cache;
  const std::vector<ProbeInput> inputs = sweep();
  const LightSetup light = test_light();
  const brdf::GlazeLayer glaze_layer = test_glaze();
  for (const auto& [name, shading] : glazed_and_bare(materials())) {
    const brdf::GlazeLayer* glaze = name.find("+glaze") != std::string::npos ? &glaze_layer : nullptr;
    auto gpu = run_probe(cache, shading, light, inputs, 128, /*linear_output=*/false, glaze);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message();
    int worst = 0;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const glm::vec3 ref = brdf::srgb_encode(reference_probe(shading, light, inputs[i], glaze));
      for (int c = 0; c < 3; ++c) {
        const int want = static_cast<int>(std::lround(ref[c] * 255.0f));
        const int got = static_cast<int>(std::lround((*gpu)[i][c] * 255.0f));
        worst = std::max(worst, std::abs(want - got));
      }
    }
    EXPECT_LE(worst, 2) << name;
  }
}

}  // namespace
}  // namespace heritage::render
