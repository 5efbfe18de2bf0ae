// A linked GLSL program for one shader variant, with cached uniform
// locations, and the cache that compiles a variant the first time a material
// asks for it and never otherwise. Requires a current GL 4.5 context.
#pragma once

#include <glm/glm.hpp>

#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/result.hpp"
#include "engine/render/gl_handle.hpp"
#include "engine/render/shader_variant.hpp"

namespace heritage::render {

class ShaderProgram {
 public:
  // Compiles and links the variant; a failure carries the driver's info log.
  static common::Result<ShaderProgram> build(ShaderVariant variant);

  ShaderVariant variant() const { return variant_; }
  GLuint id() const { return program_.get(); }
  void use() const { glUseProgram(program_.get()); }

  // -1 when the uniform is absent or optimised away (then setting it is a no-op).
  GLint location(const std::string& name) const;
  void set(const std::string& name, float value) const;
  void set(const std::string& name, int value) const;
  void set(const std::string& name, const glm::vec2& value) const;
  void set(const std::string& name, const glm::vec3& value) const;
  void set(const std::string& name, const glm::mat3& value) const;
  void set(const std::string& name, const glm::mat4& value) const;

 private:
  ShaderProgram(ShaderVariant variant, GlProgram program) : variant_(variant), program_(std::move(program)) {}
  ShaderVariant variant_;
  GlProgram program_;
  mutable std::unordered_map<std::string, GLint> locations_;
};

class ShaderCache {
 public:
  // The program for a variant, compiled on first use.
  common::Result<const ShaderProgram*> get(ShaderVariant variant);
  // The variants compiled so far, in key order: what a scene actually cost.
  std::vector<ShaderVariant> compiled() const;

 private:
  std::map<ShaderVariant::Key, std::unique_ptr<ShaderProgram>> programs_;
};

}  // namespace heritage::render
