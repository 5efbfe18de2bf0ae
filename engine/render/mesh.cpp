#include "engine/render/mesh.hpp"

#include <glm/gtc/matrix_inverse.hpp>

#include <cmath>
#include <limits>

#include "common/check.hpp"

namespace heritage::render {
namespace {
constexpr float kTwoPi = 6.28318530717958647692f;
}

void Mesh::append(const Mesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  indices.reserve(indices.size() + other.indices.size());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

void Mesh::transform(const glm::mat4& model) {
  const glm::mat3 linear(model);
  const glm::mat3 normal_matrix = glm::inverseTranspose(linear);
  for (Vertex& v : vertices) {
    v.position_m = glm::vec3(model * glm::vec4(v.position_m, 1.0f));
    v.normal = glm::normalize(normal_matrix * v.normal);
    v.tangent = glm::normalize(linear * v.tangent);
  }
}

Mesh lathe(const std::vector<ProfilePoint>& profile, int segments) {
  CHECK_GE(profile.size(), 2u);
  CHECK_GE(segments, 3);
  const std::size_t rows = profile.size();
  std::vector<float> arc(rows, 0.0f);
  for (std::size_t i = 1; i < rows; ++i) {
    const float dr = profile[i].radius_m - profile[i - 1].radius_m;
    const float dz = profile[i].height_m - profile[i - 1].height_m;
    arc[i] = arc[i - 1] + std::sqrt(dr * dr + dz * dz);
  }
  const float total = arc.back() > 0.0f ? arc.back() : 1.0f;
  Mesh mesh;
  mesh.vertices.reserve(rows * static_cast<std::size_t>(segments + 1));
  for (std::size_t i = 0; i < rows; ++i) {
    // Profile direction by central difference; the normal is it turned outwards.
    const ProfilePoint& a = profile[i == 0 ? 0 : i - 1];
    const ProfilePoint& b = profile[i + 1 < rows ? i + 1 : rows - 1];
    glm::vec2 d(b.radius_m - a.radius_m, b.height_m - a.height_m);
    const float len = glm::length(d);
    d = len > 0.0f ? d / len : glm::vec2(0.0f, 1.0f);
    const glm::vec2 n2(d.y, -d.x);  // (radial, axial)
    for (int s = 0; s <= segments; ++s) {
      const float phi = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
      const float c = std::cos(phi), sn = std::sin(phi);
      Vertex v;
      v.position_m = {profile[i].radius_m * c, profile[i].radius_m * sn, profile[i].height_m};
      v.normal = glm::normalize(glm::vec3(n2.x * c, n2.x * sn, n2.y));
      v.tangent = {-sn, c, 0.0f};
      v.uv = {static_cast<float>(s) / static_cast<float>(segments), arc[i] / total};
      mesh.vertices.push_back(v);
    }
  }
  const auto cols = static_cast<std::uint32_t>(segments + 1);
  for (std::uint32_t i = 0; i + 1 < rows; ++i) {
    for (std::uint32_t s = 0; s < static_cast<std::uint32_t>(segments); ++s) {
      const std::uint32_t a = i * cols + s, b = a + 1, c = a + cols, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  return mesh;
}

Mesh torus(float major_radius_m, float minor_radius_m, int major_segments, int minor_segments) {
  CHECK_GE(major_segments, 3);
  CHECK_GE(minor_segments, 3);
  Mesh mesh;
  for (int i = 0; i <= major_segments; ++i) {
    const float phi = kTwoPi * static_cast<float>(i) / static_cast<float>(major_segments);
    const glm::vec3 radial(std::cos(phi), std::sin(phi), 0.0f);
    for (int j = 0; j <= minor_segments; ++j) {
      const float theta = kTwoPi * static_cast<float>(j) / static_cast<float>(minor_segments);
      const glm::vec3 n = std::cos(theta) * radial + std::sin(theta) * glm::vec3(0.0f, 0.0f, 1.0f);
      Vertex v;
      v.position_m = major_radius_m * radial + minor_radius_m * n;
      v.normal = n;
      v.tangent = {-radial.y, radial.x, 0.0f};
      v.uv = {static_cast<float>(i) / static_cast<float>(major_segments),
              static_cast<float>(j) / static_cast<float>(minor_segments)};
      mesh.vertices.push_back(v);
    }
  }
  const auto cols = static_cast<std::uint32_t>(minor_segments + 1);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(major_segments); ++i) {
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(minor_segments); ++j) {
      const std::uint32_t a = i * cols + j, b = a + cols, c = a + 1, d = b + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  return mesh;
}

Mesh cone(float r0_m, float r1_m, float length_m, int segments) {
  Mesh mesh = lathe({{r0_m, 0.0f}, {r1_m, length_m}}, segments);
  // The lathe's central difference on two points gives the exact slant normal.
  auto cap = [&](float r, float z, float nz) {
    if (r <= 0.0f) return;
    Mesh c;
    Vertex center;
    center.position_m = {0.0f, 0.0f, z};
    center.normal = {0.0f, 0.0f, nz};
    center.uv = {0.5f, 0.5f};
    c.vertices.push_back(center);
    for (int s = 0; s <= segments; ++s) {
      const float phi = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
      Vertex v = center;
      v.position_m = {r * std::cos(phi), r * std::sin(phi), z};
      v.uv = {0.5f + 0.5f * std::cos(phi), 0.5f + 0.5f * std::sin(phi)};
      c.vertices.push_back(v);
    }
    for (std::uint32_t s = 1; s <= static_cast<std::uint32_t>(segments); ++s) {
      if (nz > 0.0f) c.indices.insert(c.indices.end(), {0u, s, s + 1});
      else c.indices.insert(c.indices.end(), {0u, s + 1, s});
    }
    mesh.append(c);
  };
  cap(r0_m, 0.0f, -1.0f);
  cap(r1_m, length_m, 1.0f);
  return mesh;
}

Bounds bounds(const Mesh& mesh) {
  Bounds b;
  if (mesh.vertices.empty()) return b;
  b.min_m = glm::vec3(std::numeric_limits<float>::max());
  b.max_m = glm::vec3(-std::numeric_limits<float>::max());
  for (const Vertex& v : mesh.vertices) {
    b.min_m = glm::min(b.min_m, v.position_m);
    b.max_m = glm::max(b.max_m, v.position_m);
  }
  return b;
}

}  // namespace heritage::render
