#include "engine/render/offscreen_target.hpp"

#include <cstring>

#include "common/check.hpp"

namespace heritage::render {
namespace {
GLenum internal_format(ColorFormat f) { return f == ColorFormat::rgba8 ? GL_RGBA8 : GL_RGBA32F; }
}  // namespace

OffscreenTarget::OffscreenTarget(int width_px, int height_px, ColorFormat format, int samples)
    : width_(width_px), height_(height_px), samples_(samples), format_(format),
      fbo_(GlFramebuffer::create()), color_(GlRenderbuffer::create()), depth_(GlRenderbuffer::create()) {
  CHECK_GT(width_px, 0);
  CHECK_GT(height_px, 0);
  CHECK_GE(samples, 1);
  if (samples_ > 1) {
    glNamedRenderbufferStorageMultisample(color_.get(), samples_, internal_format(format_), width_, height_);
    glNamedRenderbufferStorageMultisample(depth_.get(), samples_, GL_DEPTH_COMPONENT24, width_, height_);
    resolve_fbo_ = GlFramebuffer::create();
    resolve_color_ = GlRenderbuffer::create();
    glNamedRenderbufferStorage(resolve_color_.get(), internal_format(format_), width_, height_);
    glNamedFramebufferRenderbuffer(resolve_fbo_.get(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color_.get());
  } else {
    glNamedRenderbufferStorage(color_.get(), internal_format(format_), width_, height_);
    glNamedRenderbufferStorage(depth_.get(), GL_DEPTH_COMPONENT24, width_, height_);
  }
  glNamedFramebufferRenderbuffer(fbo_.get(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_.get());
  glNamedFramebufferRenderbuffer(fbo_.get(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.get());
  CHECK_EQ(glCheckNamedFramebufferStatus(fbo_.get(), GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
}

void OffscreenTarget::bind() const { bind_viewport(0, 0, width_, height_); }

void OffscreenTarget::bind_viewport(int x, int y, int w, int h) const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.get());
  glViewport(x, y, w, h);
}

GLuint OffscreenTarget::resolved_framebuffer() const {
  if (samples_ == 1) return fbo_.get();
  glBlitNamedFramebuffer(fbo_.get(), resolve_fbo_.get(), 0, 0, width_, height_, 0, 0, width_, height_,
                         GL_COLOR_BUFFER_BIT, GL_NEAREST);
  return resolve_fbo_.get();
}

std::vector<std::uint8_t> OffscreenTarget::read_rgba8() const {
  const GLuint src = resolved_framebuffer();
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  std::vector<std::uint8_t> pixels(row * static_cast<std::size_t>(height_));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, src);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  std::vector<std::uint8_t> flipped(pixels.size());
  for (int y = 0; y < height_; ++y)
    std::memcpy(&flipped[static_cast<std::size_t>(y) * row], &pixels[static_cast<std::size_t>(height_ - 1 - y) * row], row);
  return flipped;
}

std::vector<float> OffscreenTarget::read_rgba32f() const {
  const GLuint src = resolved_framebuffer();
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  std::vector<float> pixels(row * static_cast<std::size_t>(height_));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, src);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, pixels.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  std::vector<float> flipped(pixels.size());
  for (int y = 0; y < height_; ++y)
    std::memcpy(&flipped[static_cast<std::size_t>(y) * row], &pixels[static_cast<std::size_t>(height_ - 1 - y) * row],
                row * sizeof(float));
  return flipped;
}

}  // namespace heritage::render
