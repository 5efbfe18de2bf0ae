// RAII owners for OpenGL object names (buffers, vertex arrays, textures,
// framebuffers, renderbuffers, shaders, programs, queries), in the manner of
// MuJoCo's MjModelPtr: one move-only value per name, deleted exactly once.
// They are not thread-safe and must be destroyed while their context is
// current; GlContext outlives every owner created under it.
#pragma once

#include <epoxy/gl.h>

#include <utility>

namespace heritage::render {

template <typename Traits>
class GlHandle {
 public:
  GlHandle() = default;
  // Takes ownership of an existing name (0 means "none").
  explicit GlHandle(GLuint id) : id_(id) {}
  // Creates a fresh name with the DSA create call of Traits.
  static GlHandle create() { return GlHandle(Traits::create()); }

  GlHandle(const GlHandle&) = delete;
  GlHandle& operator=(const GlHandle&) = delete;
  GlHandle(GlHandle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  GlHandle& operator=(GlHandle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  ~GlHandle() { reset(); }

  GLuint get() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_ != 0) Traits::destroy(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

namespace gl_traits {
struct Buffer {
  static GLuint create() { GLuint id = 0; glCreateBuffers(1, &id); return id; }
  static void destroy(GLuint id) { glDeleteBuffers(1, &id); }
};
struct VertexArray {
  static GLuint create() { GLuint id = 0; glCreateVertexArrays(1, &id); return id; }
  static void destroy(GLuint id) { glDeleteVertexArrays(1, &id); }
};
struct Texture2D {
  static GLuint create() { GLuint id = 0; glCreateTextures(GL_TEXTURE_2D, 1, &id); return id; }
  static void destroy(GLuint id) { glDeleteTextures(1, &id); }
};
struct Framebuffer {
  static GLuint create() { GLuint id = 0; glCreateFramebuffers(1, &id); return id; }
  static void destroy(GLuint id) { glDeleteFramebuffers(1, &id); }
};
struct Renderbuffer {
  static GLuint create() { GLuint id = 0; glCreateRenderbuffers(1, &id); return id; }
  static void destroy(GLuint id) { glDeleteRenderbuffers(1, &id); }
};
struct TimeElapsedQuery {
  static GLuint create() { GLuint id = 0; glCreateQueries(GL_TIME_ELAPSED, 1, &id); return id; }
  static void destroy(GLuint id) { glDeleteQueries(1, &id); }
};
struct Shader {
  static void destroy(GLuint id) { glDeleteShader(id); }
};
struct Program {
  static GLuint create() { return glCreateProgram(); }
  static void destroy(GLuint id) { glDeleteProgram(id); }
};
}  // namespace gl_traits

using GlBuffer = GlHandle<gl_traits::Buffer>;
using GlVertexArray = GlHandle<gl_traits::VertexArray>;
using GlTexture = GlHandle<gl_traits::Texture2D>;
using GlFramebuffer = GlHandle<gl_traits::Framebuffer>;
using GlRenderbuffer = GlHandle<gl_traits::Renderbuffer>;
using GlTimeQuery = GlHandle<gl_traits::TimeElapsedQuery>;
using GlShader = GlHandle<gl_traits::Shader>;
using GlProgram = GlHandle<gl_traits::Program>;

}  // namespace heritage::render
