#include "engine/render/embroidery_mesh.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/check.hpp"
#include "engine/render/brdf_reference.hpp"

namespace heritage::render {

float displacement_at(const engine::HoopSpec& hoop, const FabricDisplacement& field, glm::vec2 plane_m) {
  const int n = field.nodes_per_side;
  if (n < 2 || field.displacement_m.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(n)) return 0.0f;
  const float r = static_cast<float>(hoop.radius_m);
  const float h = 2.0f * r / static_cast<float>(n - 1);
  const float fx = (plane_m.x + r) / h, fz = (plane_m.y + r) / h;
  if (fx < 0.0f || fz < 0.0f || fx > static_cast<float>(n - 1) || fz > static_cast<float>(n - 1)) return 0.0f;
  const int i = std::min(static_cast<int>(fx), n - 2), j = std::min(static_cast<int>(fz), n - 2);
  const float a = fx - static_cast<float>(i), b = fz - static_cast<float>(j);
  auto w = [&](int ii, int jj) { return field.displacement_m[static_cast<std::size_t>(jj * n + ii)]; };
  return (1 - a) * (1 - b) * w(i, j) + a * (1 - b) * w(i + 1, j) + (1 - a) * b * w(i, j + 1) + a * b * w(i + 1, j + 1);
}

void displace_fabric_vertices(const engine::HoopSpec& hoop, int resolution, const FabricDisplacement& field,
                              std::vector<float>& heights, std::vector<Vertex>& vertices) {
  CHECK_GE(resolution, 2);
  const float r = static_cast<float>(hoop.radius_m);
  const glm::vec3 c(hoop.center_m);
  const int m = resolution + 1;
  const auto count = static_cast<std::size_t>(m) * static_cast<std::size_t>(m);
  CHECK_EQ(vertices.size(), count);
  const float step = 2.0f * r / static_cast<float>(resolution);
  heights.resize(count);  // a no-op after the first call
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i)
      heights[static_cast<std::size_t>(j * m + i)] =
          displacement_at(hoop, field, {-r + static_cast<float>(i) * step, -r + static_cast<float>(j) * step});
  auto hgt = [&](int i, int j) {
    i = std::clamp(i, 0, m - 1);
    j = std::clamp(j, 0, m - 1);
    return heights[static_cast<std::size_t>(j * m + i)];
  };
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) {
      const float x = -r + static_cast<float>(i) * step, z = -r + static_cast<float>(j) * step;
      const float dhdx = (hgt(i + 1, j) - hgt(i - 1, j)) / (2.0f * step);
      const float dhdz = (hgt(i, j + 1) - hgt(i, j - 1)) / (2.0f * step);
      Vertex& v = vertices[static_cast<std::size_t>(j * m + i)];
      v.position_m = c + glm::vec3(x, hgt(i, j), z);
      v.normal = glm::normalize(glm::vec3(-dhdx, 1.0f, -dhdz));
      v.tangent = glm::normalize(glm::vec3(1.0f, dhdx, 0.0f));
      v.uv = {(x + r) / (2.0f * r), (r - z) / (2.0f * r)};
    }
  }
}

Mesh fabric_mesh(const engine::HoopSpec& hoop, int resolution, const FabricDisplacement& field) {
  CHECK_GE(resolution, 2);
  const float r = static_cast<float>(hoop.radius_m);
  const int m = resolution + 1;
  const float step = 2.0f * r / static_cast<float>(resolution);
  Mesh mesh;
  mesh.vertices.resize(static_cast<std::size_t>(m * m));
  std::vector<float> heights;
  displace_fabric_vertices(hoop, resolution, field, heights, mesh.vertices);
  // Keep the quads that reach inside the inner radius; the ring hides the
  // jagged outline.
  const float keep = r + 1.5f * step;
  for (int j = 0; j < resolution; ++j) {
    for (int i = 0; i < resolution; ++i) {
      const float x = -r + (static_cast<float>(i) + 0.5f) * step, z = -r + (static_cast<float>(j) + 0.5f) * step;
      if (x * x + z * z > keep * keep) continue;
      const auto a = static_cast<std::uint32_t>(j * m + i), b = a + 1, cc = a + static_cast<std::uint32_t>(m),
                 d = cc + 1;
      // Counter-clockwise seen from +y.
      mesh.indices.insert(mesh.indices.end(), {a, cc, d, a, d, b});
    }
  }
  return mesh;
}

Mesh hoop_rings_mesh(const engine::HoopSpec& hoop) {
  const float r = static_cast<float>(hoop.radius_m);
  const float tube = std::max(0.0025f, 0.06f * r);
  // The tori lie in the x-y plane; turn them into the fabric plane (x-z).
  const glm::mat4 place = glm::translate(glm::mat4(1.0f), glm::vec3(hoop.center_m)) *
                          glm::rotate(glm::mat4(1.0f), -1.5707963267948966f, glm::vec3(1.0f, 0.0f, 0.0f));
  Mesh inner = torus(r + tube, tube, 128, 16);
  Mesh outer = torus(r + 3.0f * tube, tube * 1.05f, 128, 16);
  // Squash both into flat bands, as hoop rings are.
  const glm::mat4 band = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 1.0f, 1.8f));
  inner.transform(place * band);
  outer.transform(place * glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 0.3f * tube)) * band);
  inner.append(outer);
  return inner;
}

float uv_thread_angle(glm::dvec3 direction) {
  return static_cast<float>(std::atan2(-direction.z, direction.x));
}

ThreadSample satin_thread_at(const engine::HoopSpec& hoop, const std::vector<engine::tasks::StencilTarget>& stencil,
                             double spacing_m, const SatinStitchOptions& options, glm::vec2 plane_m) {
  ThreadSample best;
  // The woven ground: fine warp threads along the hoop's thread direction.
  const glm::dvec3 warp(std::cos(hoop.thread_direction_rad), 0.0, std::sin(hoop.thread_direction_rad));
  best.angle_rad = uv_thread_angle(warp);
  // Uniform shade: the weave's own pitch (well under a millimetre) would only
  // alias at viewing distance, since the map has no mip chain.
  best.shade = options.ground_shade;
  const float half_width = 0.5f * options.ribbon_fill * static_cast<float>(spacing_m);
  float best_score = std::numeric_limits<float>::max();
  for (std::size_t k = 0; k + 1 < stencil.size(); ++k) {
    const auto& a = stencil[k];
    const auto& b = stencil[k + 1];
    if (a.stitch != b.stitch || a.line != 0 || b.line != 1) continue;
    const glm::vec2 p0(a.plane_m), p1(b.plane_m);
    const glm::vec2 axis = p1 - p0;
    const float len = glm::length(axis);
    if (len <= 0.0f) continue;
    const glm::vec2 dir = axis / len;
    const glm::vec2 rel = plane_m - p0;
    const float along = glm::dot(rel, dir);
    const float across = dir.x * rel.y - dir.y * rel.x;
    // The thread pinches into its holes at both ends.
    const float end = std::min(along, len - along);
    if (end < -half_width) continue;
    const float local_half = half_width * std::clamp(0.35f + end / (1.5f * half_width), 0.35f, 1.0f);
    const float c = across / local_half;
    if (std::abs(c) > 1.0f || along < 0.0f || along > len) continue;
    const float score = std::abs(c);
    if (score >= best_score) continue;
    best_score = score;
    best.angle_rad = uv_thread_angle(a.stitch_direction);
    // A round thread darkens towards its sides, and so does each strand.
    const float strands = static_cast<float>(std::max(1, options.strands));
    const float s = std::fmod((c + 1.0f) * 0.5f * strands, 1.0f) * 2.0f - 1.0f;
    best.shade = (0.55f + 0.45f * brdf::sin_from_cos(c)) * (0.8f + 0.2f * brdf::sin_from_cos(s));
    best.coverage = 1.0f;
  }
  return best;
}

ThreadMap satin_thread_map(const engine::HoopSpec& hoop, const std::vector<engine::tasks::StencilTarget>& stencil,
                           double spacing_m, int resolution, const SatinStitchOptions& options) {
  CHECK_GE(resolution, 1);
  ThreadMap map;
  map.width = map.height = resolution;
  map.texels.resize(static_cast<std::size_t>(resolution) * static_cast<std::size_t>(resolution));
  const float r = static_cast<float>(hoop.radius_m);
  for (int y = 0; y < resolution; ++y) {
    for (int x = 0; x < resolution; ++x) {
      const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(resolution);
      const float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(resolution);
      const glm::vec2 plane(-r + 2.0f * r * u, r - 2.0f * r * v);  // inverse of fabric_mesh's uv
      const ThreadSample t = satin_thread_at(hoop, stencil, spacing_m, options, plane);
      const glm::vec2 code = brdf::encode_thread_tangent(t.angle_rad);
      map.texels[static_cast<std::size_t>(y * resolution + x)] = glm::vec4(code, t.shade, t.coverage);
    }
  }
  return map;
}

}  // namespace heritage::render
