#include "engine/render/shader_program.hpp"

#include <glm/gtc/type_ptr.hpp>

#include "engine/render/shader_sources.hpp"

namespace heritage::render {
namespace {

std::string shader_log(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string text(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
  glGetShaderInfoLog(shader, length, nullptr, text.data());
  while (!text.empty() && (text.back() == '\0' || text.back() == '\n')) text.pop_back();
  return text;
}

common::Result<GlShader> compile(GLenum stage, const std::string& source, const std::string& what) {
  GlShader shader(glCreateShader(stage));
  const char* text = source.c_str();
  glShaderSource(shader.get(), 1, &text, nullptr);
  glCompileShader(shader.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) return common::failure("", what, "GLSL compile failed: " + shader_log(shader.get()));
  return shader;
}

}  // namespace

common::Result<ShaderProgram> ShaderProgram::build(ShaderVariant variant) {
  const AssembledProgram sources = assemble_program(variant);
  const std::string name = variant_name(variant);
  auto vs = compile(GL_VERTEX_SHADER, sources.vertex, name + " (vertex)");
  HERITAGE_TRY(vs);
  auto fs = compile(GL_FRAGMENT_SHADER, sources.fragment, name + " (fragment)");
  HERITAGE_TRY(fs);
  GlProgram program = GlProgram::create();
  glAttachShader(program.get(), vs->get());
  glAttachShader(program.get(), fs->get());
  glLinkProgram(program.get());
  glDetachShader(program.get(), vs->get());
  glDetachShader(program.get(), fs->get());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program.get(), GL_INFO_LOG_LENGTH, &length);
    std::string text(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetProgramInfoLog(program.get(), length, nullptr, text.data());
    return common::failure("", name, "GLSL link failed: " + text);
  }
  return ShaderProgram(variant, std::move(program));
}

GLint ShaderProgram::location(const std::string& name) const {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  const GLint loc = glGetUniformLocation(program_.get(), name.c_str());
  locations_.emplace(name, loc);
  return loc;
}

void ShaderProgram::set(const std::string& name, float value) const {
  glProgramUniform1f(program_.get(), location(name), value);
}
void ShaderProgram::set(const std::string& name, int value) const {
  glProgramUniform1i(program_.get(), location(name), value);
}
void ShaderProgram::set(const std::string& name, const glm::vec2& value) const {
  glProgramUniform2fv(program_.get(), location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::vec3& value) const {
  glProgramUniform3fv(program_.get(), location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::mat3& value) const {
  glProgramUniformMatrix3fv(program_.get(), location(name), 1, GL_FALSE, glm::value_ptr(value));
}
void ShaderProgram::set(const std::string& name, const glm::mat4& value) const {
  glProgramUniformMatrix4fv(program_.get(), location(name), 1, GL_FALSE, glm::value_ptr(value));
}

common::Result<const ShaderProgram*> ShaderCache::get(ShaderVariant variant) {
  auto it = programs_.find(variant.key);
  if (it != programs_.end()) return static_cast<const ShaderProgram*>(it->second.get());
  auto built = ShaderProgram::build(variant);
  HERITAGE_TRY(built);
  auto owned = std::make_unique<ShaderProgram>(std::move(built).value());
  const ShaderProgram* raw = owned.get();
  programs_.emplace(variant.key, std::move(owned));
  return raw;
}

std::vector<ShaderVariant> ShaderCache::compiled() const {
  std::vector<ShaderVariant> out;
  for (const auto& [key, program] : programs_) out.push_back(ShaderVariant{key});
  return out;
}

}  // namespace heritage::render
