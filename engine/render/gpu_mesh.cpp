#include "engine/render/gpu_mesh.hpp"

#include <cstddef>

#include "common/check.hpp"

namespace heritage::render {

GpuMesh::GpuMesh(const Mesh& mesh)
    : vertices_(GlBuffer::create()),
      indices_(GlBuffer::create()),
      vao_(GlVertexArray::create()),
      vertex_count_(mesh.vertices.size()),
      index_count_(static_cast<GLsizei>(mesh.indices.size())) {
  CHECK(!mesh.vertices.empty());
  glNamedBufferStorage(vertices_.get(), static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)),
                       mesh.vertices.data(), GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(indices_.get(), static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                       mesh.indices.data(), 0);
  const GLuint vao = vao_.get();
  glVertexArrayVertexBuffer(vao, 0, vertices_.get(), 0, sizeof(Vertex));
  glVertexArrayElementBuffer(vao, indices_.get());
  auto attrib = [vao](GLuint location, GLint size, std::size_t offset) {
    glEnableVertexArrayAttrib(vao, location);
    glVertexArrayAttribFormat(vao, location, size, GL_FLOAT, GL_FALSE, static_cast<GLuint>(offset));
    glVertexArrayAttribBinding(vao, location, 0);
  };
  attrib(0, 3, offsetof(Vertex, position_m));
  attrib(1, 3, offsetof(Vertex, normal));
  attrib(2, 3, offsetof(Vertex, tangent));
  attrib(3, 2, offsetof(Vertex, uv));
}

void GpuMesh::update_vertices(const std::vector<Vertex>& vertices) {
  CHECK_EQ(vertices.size(), vertex_count_);
  glNamedBufferSubData(vertices_.get(), 0, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data());
}

void GpuMesh::draw() const {
  glBindVertexArray(vao_.get());
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
}

}  // namespace heritage::render
