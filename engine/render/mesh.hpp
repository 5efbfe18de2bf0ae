// A CPU triangle mesh (positions in metres, unit normals, unit tangents along
// +u of the uv chart, uvs) and the generic builders the procedural scene
// meshes are made of: a lathe (surface of revolution), a torus and a capped
// cone/cylinder. Pure value code: no GL, no scene file.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace heritage::render {

struct Vertex {
  glm::vec3 position_m{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  glm::vec3 tangent{1.0f, 0.0f, 0.0f};
  glm::vec2 uv{0.0f};
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles, counter-clockwise from outside

  std::size_t triangle_count() const { return indices.size() / 3; }
  // Appends other, offsetting its indices.
  void append(const Mesh& other);
  // Applies a rigid or scaling transform to positions, normals and tangents.
  void transform(const glm::mat4& model);
};

// One point of a lathe profile: the radius from the axis and the height
// along it, both in metres, in order from bottom to top.
struct ProfilePoint {
  float radius_m = 0.0f;
  float height_m = 0.0f;
};

// Revolves the profile about +z (the up axis) with `segments` slices. u runs
// around the axis (the tangent is circumferential), v along the profile's arc
// length. Normals point away from the axis for a profile listed bottom to top.
Mesh lathe(const std::vector<ProfilePoint>& profile, int segments);

// A torus around +z: major radius R, minor radius r [m].
Mesh torus(float major_radius_m, float minor_radius_m, int major_segments, int minor_segments);

// A cone frustum along +z from z = 0 (radius r0) to z = length (radius r1),
// with flat caps where a radius is positive.
Mesh cone(float r0_m, float r1_m, float length_m, int segments);

// Axis-aligned bounding box of a mesh's positions.
struct Bounds {
  glm::vec3 min_m{0.0f};
  glm::vec3 max_m{0.0f};
  glm::vec3 center() const { return 0.5f * (min_m + max_m); }
  float radius() const { return 0.5f * glm::length(max_m - min_m); }
};
Bounds bounds(const Mesh& mesh);

}  // namespace heritage::render
