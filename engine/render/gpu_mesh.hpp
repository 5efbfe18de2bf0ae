// A Mesh uploaded to GL: one interleaved vertex buffer, one index buffer and
// the vertex array that binds them to the surface shader's attribute
// locations (0 position, 1 normal, 2 tangent, 3 uv).
#pragma once

#include "engine/render/gl_handle.hpp"
#include "engine/render/mesh.hpp"

namespace heritage::render {

class GpuMesh {
 public:
  explicit GpuMesh(const Mesh& mesh);
  // Replaces the vertex data in place (same vertex count): a displaced fabric.
  void update_vertices(const std::vector<Vertex>& vertices);
  void draw() const;
  std::size_t vertex_count() const { return vertex_count_; }

 private:
  GlBuffer vertices_;
  GlBuffer indices_;
  GlVertexArray vao_;
  std::size_t vertex_count_ = 0;
  GLsizei index_count_ = 0;
};

}  // namespace heritage::render
