#include "engine/render/vase_mesh.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

#include "engine/physics/vase_surface.hpp"

namespace heritage::render {
namespace {

// The lathe revolves about +z; the scene's axis is +y.
const glm::mat4 kZUpToYUp = glm::rotate(glm::mat4(1.0f), -1.5707963267948966f, glm::vec3(1.0f, 0.0f, 0.0f));

}  // namespace

Mesh vase_mesh(const engine::VaseSpec& vase, const VaseMeshOptions& options) {
  const std::vector<engine::ProfilePoint> curve = engine::physics::sample_profile(vase, options.profile_samples);
  std::vector<ProfilePoint> side;
  side.reserve(curve.size());
  for (const auto& p : curve) side.push_back({static_cast<float>(p.radius_m), static_cast<float>(p.height_m)});
  Mesh mesh = lathe(side, options.segments);

  // Lip and inner neck: in across the wall, then down the inside for a
  // quarter of the height, following the outer curve less the wall.
  const float top = side.back().height_m;
  std::vector<ProfilePoint> inner;
  inner.push_back(side.back());
  for (int k = 0; k <= 12; ++k) {
    const float h = top - 0.25f * top * static_cast<float>(k) / 12.0f;
    const double r = engine::physics::profile_radius_m(vase, h);
    inner.push_back({std::max(0.001f, static_cast<float>(r) - options.wall_thickness_m), h});
  }
  Mesh neck = lathe(inner, options.segments);
  for (Vertex& v : neck.vertices) v.uv.y = 1.0f;
  mesh.append(neck);

  // The foot: a disc from the axis out to the first profile point, facing down.
  Mesh foot = lathe({{0.0f, 0.0f}, {side.front().radius_m, 0.0f}}, options.segments);
  for (Vertex& v : foot.vertices) v.uv.y = 0.0f;
  mesh.append(foot);

  mesh.transform(kZUpToYUp);
  return mesh;
}

glm::mat4 vase_model_matrix(const engine::VaseSpec& vase, double turntable_angle_rad) {
  return vase_model_matrix(vase.base_center_m, turntable_angle_rad);
}

glm::mat4 vase_model_matrix(const glm::dvec3& base_center_m, double turntable_angle_rad) {
  const glm::vec3 base(base_center_m);
  // A right-handed turn about +y takes +z toward +x; the scene's positive
  // angle takes +x toward +z, hence the minus.
  return glm::translate(glm::mat4(1.0f), base) *
         glm::rotate(glm::mat4(1.0f), -static_cast<float>(turntable_angle_rad), glm::vec3(0.0f, 1.0f, 0.0f));
}

Mesh turntable_mesh(const engine::VaseSpec& vase) {
  float r_max = 0.0f;
  for (const auto& p : vase.profile) r_max = std::max(r_max, static_cast<float>(p.radius_m));
  const float radius = 1.6f * r_max, thickness = 0.008f;
  Mesh disc = cone(radius, radius, thickness, 96);
  disc.transform(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -thickness, 0.0f)) * kZUpToYUp);
  return disc;
}

}  // namespace heritage::render
