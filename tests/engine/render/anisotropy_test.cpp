// The seed's visual claim, measured on the GPU: rotate the light over a flat
// silk patch seen from above and track the specular highlight in the
// rendered float image. With Kajiya-Kay it moves along the threads (for two
// thread directions); with Blinn-Phong it moves the same way whatever the
// threads do. brdf_reference_test.cpp checks the same on the CPU.
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "engine/render/embroidery_mesh.hpp"
#include "engine/render/offscreen_target.hpp"
#include "engine/render/renderer.hpp"
#include "tests/engine/render/gl_test.hpp"

namespace heritage::render {
namespace {

class AnisotropyTest : public testing::GlTest {};

constexpr int kSize = 192;

// Highlight centroid [px] (x right, y down = +z) of the specular-only image.
glm::vec2 highlight(Renderer& renderer, float light_azimuth_rad) {
  const float el = 70.0f * 3.14159265f / 180.0f;
  LightSetup light;
  light.direction_world = glm::vec3(std::cos(el) * std::cos(light_azimuth_rad), std::sin(el),
                                    std::cos(el) * std::sin(light_azimuth_rad));
  light.color = glm::vec3(1.0f);
  CameraView cam;
  cam.eye_position_m = glm::vec3(0.0f, 0.15f, 0.0f);
  cam.view = glm::lookAt(cam.eye_position_m, glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, -1.0f));
  cam.projection = glm::perspective(2.0f * std::atan(0.105f / 0.15f), 1.0f, 0.01f, 1.0f);
  OffscreenTarget target(kSize, kSize, ColorFormat::rgba32f);
  target.bind();
  DrawOptions o;
  o.linear_output = true;
  o.background_linear = glm::vec3(0.0f);
  o.timed = false;
  EXPECT_TRUE(renderer.draw(cam, light, o).ok());
  const std::vector<float> px = target.read_rgba32f();
  std::vector<float> values(kSize * kSize);
  for (int i = 0; i < kSize * kSize; ++i) values[static_cast<std::size_t>(i)] = px[static_cast<std::size_t>(i) * 4];
  std::vector<float> sorted = values;
  const std::size_t q = sorted.size() * 98 / 100;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(q), sorted.end());
  const float threshold = sorted[q];
  glm::vec2 sum(0.0f);
  float w = 0.0f;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const float v = values[static_cast<std::size_t>(y * kSize + x)];
      if (v < threshold || v <= 0.0f) continue;
      sum += v * glm::vec2(x + 0.5f, y + 0.5f);
      w += v;
    }
  return sum / std::max(w, 1e-12f);
}

std::unique_ptr<Renderer> flat_patch(const MaterialShading& shading, float thread_angle_rad) {
  engine::HoopSpec hoop;
  hoop.radius_m = 0.1;
  RenderScene rs;
  RenderMaterial m;
  m.name = "silk";
  m.shading = shading;
  // A uniform map: the scene-frame thread direction in the fabric's uv convention.
  const float uv_angle = uv_thread_angle(glm::dvec3(std::cos(thread_angle_rad), 0.0, std::sin(thread_angle_rad)));
  m.thread_map = ThreadMap{1, 1, {glm::vec4(brdf::encode_thread_tangent(uv_angle), 1.0f, 1.0f)}};
  rs.materials.push_back(std::move(m));
  RenderObject o;
  o.name = "fabric";
  o.role = ObjectRole::fabric;
  o.mesh = fabric_mesh(hoop, 64);
  rs.objects.push_back(std::move(o));
  auto r = Renderer::create(rs, true);
  EXPECT_TRUE(r.ok());
  return r.ok() ? std::move(r).value() : nullptr;
}

TEST_F(AnisotropyTest, KajiyaKayHighlightMovesAlongThreadsBlinnPhongIgnoresThem) {
  brdf::KajiyaKay kk;
  kk.k_a = kk.k_d = 0.0f;
  kk.k_s = 1.0f;
  kk.p = 80.0f;
  kk.specular_color = glm::vec3(1.0f);
  brdf::BlinnPhong bp;
  bp.k_a = bp.k_d = 0.0f;
  bp.k_s = 1.0f;
  bp.shininess = 80.0f;
  bp.specular_color = glm::vec3(1.0f);
  glm::vec2 bp_reference(0.0f);
  for (float thread_deg : {0.0f, 60.0f}) {
    const float th = thread_deg * 3.14159265f / 180.0f;
    const glm::vec2 t(std::cos(th), std::sin(th));  // image axes: x = +x, y = +z
    auto kk_r = flat_patch(kk, th);
    auto bp_r = flat_patch(bp, th);
    ASSERT_TRUE(kk_r && bp_r);
    const glm::vec2 kk_move = highlight(*kk_r, 0.0f) - highlight(*kk_r, 1.2f);
    const glm::vec2 bp_move = highlight(*bp_r, 0.0f) - highlight(*bp_r, 1.2f);
    const float along = std::abs(glm::dot(glm::normalize(kk_move), t));
    RecordProperty("kk_along_" + std::to_string(static_cast<int>(thread_deg)), std::to_string(along));
    EXPECT_GT(along, 0.95f) << "thread " << thread_deg << " deg; KK moved " << kk_move.x << "," << kk_move.y;
    EXPECT_GT(glm::length(kk_move), 5.0f);  // pixels
    if (thread_deg == 0.0f) bp_reference = bp_move;
    EXPECT_LT(glm::length(bp_move - bp_reference), 0.5f) << "Blinn-Phong moved differently with the threads";
    EXPECT_GT(glm::length(bp_move), 5.0f);
  }
}

}  // namespace
}  // namespace heritage::render
