// The embroidery hoop with its silk patch: the fabric as a height-field mesh
// displaced by the engine's deformation field (the snapshot's per-node +y
// displacement on the FabricGrid), the two wooden rings, and the satin-stitch
// thread map whose tangents follow the stencil's stitch directions over a
// ground woven along the hoop's thread direction. Scene frame throughout
// (fabric plane x-z, normal +y).
#pragma once

#include <glm/glm.hpp>

#include <span>
#include <vector>

#include "engine/render/mesh.hpp"
#include "engine/render/textures.hpp"
#include "engine/scene/scene.hpp"
#include "engine/tasks/stencil.hpp"

namespace heritage::render {

// The engine's fabric displacement: nodes_per_side^2 values [m] along +y,
// row-major (j * n + i), node (i, j) at x = cx - R + i h, z = cz - R + j h
// with h = 2R / (n - 1) (engine/physics/fabric.hpp). Empty: a flat patch.
struct FabricDisplacement {
  int nodes_per_side = 0;
  std::span<const float> displacement_m;
};

// Bilinear interpolation of the displacement at a fabric-plane point (x, z)
// relative to the hoop centre [m]; 0 outside the grid or when empty.
float displacement_at(const engine::HoopSpec& hoop, const FabricDisplacement& field, glm::vec2 plane_m);

// The fabric disc on a (resolution + 1)^2 grid clipped to the hoop's inner
// radius. uv: u = (x - cx + R) / 2R, v = (cz + R - z) / 2R, so with the
// tangent along +x the shader's bitangent n x t = -z is +v. Normals and
// tangents follow the displaced surface.
Mesh fabric_mesh(const engine::HoopSpec& hoop, int resolution, const FabricDisplacement& field = {});

// Rewrites, in place, the vertices of a fabric_mesh(hoop, resolution) for a
// new displacement field: positions, normals and tangents (uvs as built;
// the index buffer is unchanged). `heights` is scratch, sized on the first
// call and reused, so a caller that keeps it allocates nothing per frame.
void displace_fabric_vertices(const engine::HoopSpec& hoop, int resolution, const FabricDisplacement& field,
                              std::vector<float>& heights, std::vector<Vertex>& vertices);

// Inner and outer rings (tori) clamping the fabric at the inner radius.
Mesh hoop_rings_mesh(const engine::HoopSpec& hoop);

// A thread angle in the map's uv convention for a scene-frame direction in
// the fabric plane (x, z): t = atan2(-dz, dx).
float uv_thread_angle(glm::dvec3 direction);

struct SatinStitchOptions {
  float ribbon_fill = 0.92f;  // thread width as a fraction of the stitch spacing
  int strands = 4;            // floss strands across one stitch
  float ground_shade = 0.6f; // the woven ground under the stitches
};

// The thread at a fabric-plane point: what the map stores before filtering.
struct ThreadSample {
  float angle_rad = 0.0f;  // uv thread angle
  float shade = 1.0f;
  float coverage = 0.0f;   // 1 on a stitch, 0 on the ground
};
// The analytic tangent field: the stitch (ribbon from a stitch's line-0 to
// its line-1 target) under the point, else the woven ground.
ThreadSample satin_thread_at(const engine::HoopSpec& hoop, const std::vector<engine::tasks::StencilTarget>& stencil,
                             double spacing_m, const SatinStitchOptions& options, glm::vec2 plane_m);

// The thread map sampled from satin_thread_at at texel centres.
ThreadMap satin_thread_map(const engine::HoopSpec& hoop, const std::vector<engine::tasks::StencilTarget>& stencil,
                           double spacing_m, int resolution, const SatinStitchOptions& options = {});

}  // namespace heritage::render
