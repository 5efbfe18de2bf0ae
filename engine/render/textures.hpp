// CPU images the renderer samples, their procedural makers, and their GL
// upload: the blue-and-white porcelain albedo (8-bit sRGB) and the satin
// thread map (float RGBA: the doubled-angle thread code, the thread shade and
// the stitch coverage). The thread map's content comes from
// embroidery_mesh.hpp; this header only stores and uploads it.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "engine/render/gl_handle.hpp"

namespace heritage::render {

struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // row 0 is v = 0, sRGB encoded
};

struct ThreadMap {
  int width = 0;
  int height = 0;
  // Per texel, row 0 at v = 0: (cos 2t, sin 2t) of the thread angle t in uv
  // (from +u toward +v), the thread shade in [0, 1], the stitch coverage in [0, 1].
  std::vector<glm::vec4> texels;
  std::size_t memory_bytes() const { return texels.size() * sizeof(glm::vec4); }
};

// Cobalt-blue decoration on white porcelain for a lathed vase's uv chart
// (u around the axis, v along the profile from the foot): bands at foot,
// shoulder and lip, a lotus-petal band and a scrolling vine in the belly.
// Colours are linear RGB, encoded to sRGB here.
RgbaImage blue_and_white_pattern(int width, int height, const glm::vec3& porcelain_linear,
                                 const glm::vec3& cobalt_linear);

// A 1x1 image of one linear colour (materials without a pattern).
RgbaImage solid_image(const glm::vec3& linear);

// Uploads with mipmaps and trilinear, repeat-in-u filtering.
GlTexture upload_srgb_texture(const RgbaImage& image);
// How the thread map is stored on the GPU. Both keep a mip chain sampled
// GL_LINEAR_MIPMAP_NEAREST (one bilinear fetch from the level that fits the
// footprint: no aliasing of the stitches when minified). Averaging codes in
// the chain shortens them where threads cross, which decode_thread_tangent
// handles.
//  - rgba16f (default): half floats, the code as is. At 1024^2 the
//    Kajiya-Kay highlight error against the analytic field is mean 0.0030,
//    p99 2e-7 (bench/render/tangent_map_bench.cpp).
//  - rgba8: 8-bit unorm, the code as 0.5 + 0.5 c: half the memory, but the
//    quantized angle (~0.25 deg) raises that error to mean 0.0047, p99 0.026;
//    on llvmpipe it measured no faster within the noise of this machine.
enum class ThreadMapFormat { rgba16f, rgba8 };

// The shader's code = texel.rg * scale + bias for a format (u_thread_code_decode).
glm::vec2 thread_code_decode(ThreadMapFormat format);
// The texel a format stores for a map texel, read back as floats (what
// bilinear filtering of the GPU texture interpolates), for CPU models of it.
glm::vec4 stored_thread_texel(const glm::vec4& texel, ThreadMapFormat format);

GlTexture upload_thread_map(const ThreadMap& map, ThreadMapFormat format = ThreadMapFormat::rgba16f);

// The glaze thickness map [m] (row-major, row 0 at v = 0: engine::Snapshot's
// layout) as R32F with bilinear filtering, repeat around the vase (u) and
// clamped along the profile (v). update_glaze_map() rewrites all texels in
// place with glTextureSubImage2D (no reallocation).
GlTexture upload_glaze_map(int width, int height, std::span<const float> thickness_m);
void update_glaze_map(const GlTexture& texture, int width, int height, std::span<const float> thickness_m);

}  // namespace heritage::render
