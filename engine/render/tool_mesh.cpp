#include "engine/render/tool_mesh.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace heritage::render {
namespace {

// cone() builds along +z; tools stand along +y.
const glm::mat4 kZToY = glm::rotate(glm::mat4(1.0f), -1.5707963267948966f, glm::vec3(1.0f, 0.0f, 0.0f));

Mesh along_y(Mesh m, float y0) {
  m.transform(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, y0, 0.0f)) * kZToY);
  return m;
}

}  // namespace

std::vector<ToolPart> tool_parts(const engine::ToolSpec& tool) {
  const float length = static_cast<float>(tool.length_m);
  std::vector<ToolPart> parts;
  if (tool.kind == engine::ToolKind::needle) {
    const float r = std::max(0.0003f, static_cast<float>(tool.tip_radius_m));
    const float point = 6.0f * r;
    brdf::CookTorrance steel;
    steel.albedo = glm::vec3(0.02f);
    steel.f0 = glm::vec3(0.56f, 0.57f, 0.58f);  // iron/steel reflectance
    steel.perceptual_roughness = 0.22f;
    Mesh m = along_y(cone(0.0f, r, point, 24), 0.0f);
    m.append(along_y(cone(r, r, length - point - 3.0f * r, 24), point));
    // The eye end: slightly flattened and rounded off.
    m.append(along_y(cone(r, 0.6f * r, 3.0f * r, 24), length - 3.0f * r));
    parts.push_back({"needle", std::move(m), steel});
    return parts;
  }
  const float tuft_r = std::max(0.001f, static_cast<float>(tool.tip_radius_m));
  const float tuft_len = 0.22f * length, ferrule_len = 0.12f * length;
  brdf::CookTorrance bristle;
  bristle.albedo = glm::vec3(0.09f, 0.06f, 0.04f);
  bristle.perceptual_roughness = 0.6f;
  brdf::CookTorrance ferrule;
  ferrule.albedo = glm::vec3(0.02f);
  ferrule.f0 = glm::vec3(0.95f, 0.64f, 0.54f);  // copper
  ferrule.perceptual_roughness = 0.3f;
  brdf::CookTorrance bamboo;
  bamboo.albedo = glm::vec3(0.55f, 0.40f, 0.18f);
  bamboo.perceptual_roughness = 0.35f;
  parts.push_back({"bristles", along_y(cone(0.35f * tuft_r, tuft_r, tuft_len, 32), 0.0f), bristle});
  parts.push_back({"ferrule", along_y(cone(1.05f * tuft_r, 0.9f * tuft_r, ferrule_len, 32), tuft_len), ferrule});
  parts.push_back({"handle", along_y(cone(0.75f * tuft_r, 0.6f * tuft_r, length - tuft_len - ferrule_len, 32),
                                     tuft_len + ferrule_len),
                   bamboo});
  return parts;
}

glm::mat4 tool_model_matrix(const glm::dvec3& tip_m, double tilt_rad) {
  return glm::translate(glm::mat4(1.0f), glm::vec3(tip_m)) *
         glm::rotate(glm::mat4(1.0f), static_cast<float>(tilt_rad), glm::vec3(0.0f, 0.0f, 1.0f));
}

}  // namespace heritage::render
