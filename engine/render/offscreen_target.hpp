// A framebuffer object to render into without a window: an 8-bit RGBA (sRGB
// encoded by the shaders) or 32-bit float RGBA colour attachment, a depth
// buffer, optional multisampling resolved on readback. Readback returns rows
// top to bottom, as an image file wants them.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/render/gl_handle.hpp"

namespace heritage::render {

enum class ColorFormat { rgba8, rgba32f };

class OffscreenTarget {
 public:
  OffscreenTarget(int width_px, int height_px, ColorFormat format, int samples = 1);

  int width() const { return width_; }
  int height() const { return height_; }
  // Binds for drawing and sets the viewport to the whole target.
  void bind() const;
  // Binds and sets the viewport to a sub-rectangle (x, y from the bottom left).
  void bind_viewport(int x, int y, int w, int h) const;

  std::vector<std::uint8_t> read_rgba8() const;  // width*height*4, top row first
  std::vector<float> read_rgba32f() const;       // width*height*4, top row first

 private:
  GLuint resolved_framebuffer() const;
  int width_, height_, samples_;
  ColorFormat format_;
  GlFramebuffer fbo_;
  GlRenderbuffer color_;
  GlRenderbuffer depth_;
  GlFramebuffer resolve_fbo_;
  GlRenderbuffer resolve_color_;
};

}  // namespace heritage::render
