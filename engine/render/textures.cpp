#include "engine/render/textures.hpp"

#include <algorithm>
#include <cmath>

#include "common/check.hpp"
#include "engine/render/brdf_reference.hpp"

namespace heritage::render {
namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

float smooth_band(float x, float lo, float hi, float edge) {
  const float a = std::clamp((x - lo) / edge, 0.0f, 1.0f);
  const float b = std::clamp((hi - x) / edge, 0.0f, 1.0f);
  return std::min(a, b);
}

std::uint8_t to_code(float linear) {
  return static_cast<std::uint8_t>(std::lround(brdf::srgb_encode_channel(linear) * 255.0f));
}

// Cobalt coverage in [0, 1] of the decoration at (u, v).
float cobalt_coverage(float u, float v) {
  float c = 0.0f;
  // Plain bands: foot, below the shoulder, at the neck and lip.
  c = std::max(c, smooth_band(v, 0.03f, 0.07f, 0.004f));
  c = std::max(c, smooth_band(v, 0.58f, 0.60f, 0.003f));
  c = std::max(c, smooth_band(v, 0.80f, 0.815f, 0.003f));
  c = std::max(c, smooth_band(v, 0.95f, 0.985f, 0.004f));
  // Lotus petals at the foot: 16 pointed arches between v = 0.09 and 0.24.
  {
    const float petals = 16.0f;
    const float x = std::fmod(u * petals, 1.0f) - 0.5f;  // [-0.5, 0.5] across one petal
    const float t = (v - 0.09f) / 0.15f;                  // [0, 1] up the petal
    if (t > 0.0f && t < 1.0f) {
      const float half_width = 0.42f * std::sqrt(std::max(0.0f, 1.0f - t * t));
      const float outline = std::abs(std::abs(x) - half_width);
      c = std::max(c, std::clamp(1.6f - outline / 0.045f, 0.0f, 1.0f));
      // Each petal's inner wash, paler.
      if (std::abs(x) < half_width - 0.08f) c = std::max(c, 0.55f * (1.0f - 0.6f * t));
    }
  }
  // The belly: a scrolling vine (a sinusoid around the vase) with leaves and
  // open flowers on alternate crests.
  {
    const float lobes = 5.0f;
    const float centre = 0.42f, amplitude = 0.08f;
    const float phase = kTwoPi * lobes * u;
    const float vine_v = centre + amplitude * std::sin(phase);
    const float d = std::abs(v - vine_v);
    c = std::max(c, std::clamp(1.5f - d / 0.008f, 0.0f, 1.0f));
    // Leaves: small filled ellipses alternating above and below the vine.
    for (int k = 0; k < static_cast<int>(6 * lobes); ++k) {
      const float ul = (static_cast<float>(k) + 0.5f) / (6.0f * lobes);
      float du = u - ul;
      du -= std::round(du);
      const float side = (k % 2 == 0) ? 1.0f : -1.0f;
      const float vl = centre + amplitude * std::sin(kTwoPi * lobes * ul) + side * 0.03f;
      const float ex = du * 3.0f / 0.022f, ey = (v - vl) / 0.016f;
      const float e = ex * ex + ey * ey;
      if (e < 1.0f) c = std::max(c, 0.85f);
    }
    for (int k = 0; k < static_cast<int>(2 * lobes); ++k) {
      // Crest k at phase pi/2 + k pi.
      const float uc = (0.25f + 0.5f * static_cast<float>(k)) / lobes;
      float du = u - uc;
      du -= std::round(du);
      const float vc = centre + amplitude * (k % 2 == 0 ? 1.0f : -1.0f) * 1.9f;
      const float dx = du * 3.0f, dy = v - vc;  // u spans ~3x the height in length
      const float r = std::sqrt(dx * dx + dy * dy);
      const float ang = std::atan2(dy, dx);
      // Eight-petalled flower: a rose curve filled, with a pale centre.
      const float petal = 0.075f * (0.55f + 0.45f * std::abs(std::cos(4.0f * ang)));
      if (r < petal) c = std::max(c, r < 0.012f ? 0.25f : 0.95f);
      else c = std::max(c, std::clamp(1.0f - (r - petal) / 0.004f, 0.0f, 1.0f) * 0.95f);
    }
  }
  // The shoulder: a key-fret (meander) band between v = 0.62 and 0.76.
  {
    const float t = (v - 0.63f) / 0.12f;
    if (t > 0.0f && t < 1.0f) {
      const float cells = 24.0f;
      const float x = std::fmod(u * cells, 1.0f);
      const bool line = (t < 0.12f) || (t > 0.88f) || (x < 0.12f && t < 0.75f) ||
                        (x > 0.45f && x < 0.57f && t > 0.25f) || (t > 0.38f && t < 0.5f && x > 0.12f && x < 0.57f);
      if (line) c = std::max(c, 0.9f);
    }
  }
  return c;
}

}  // namespace

RgbaImage blue_and_white_pattern(int width, int height, const glm::vec3& porcelain_linear,
                                 const glm::vec3& cobalt_linear) {
  CHECK_GT(width, 0);
  CHECK_GT(height, 0);
  RgbaImage img;
  img.width = width;
  img.height = height;
  img.rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(width);
      const float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(height);
      // Cobalt under a glaze pools: the painted strokes vary a little in depth.
      const float c = cobalt_coverage(u, v) * (0.85f + 0.15f * std::sin(37.0f * u + 23.0f * v));
      const glm::vec3 col = glm::mix(porcelain_linear, cobalt_linear, std::clamp(c, 0.0f, 1.0f));
      const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
      img.rgba[i + 0] = to_code(col.r);
      img.rgba[i + 1] = to_code(col.g);
      img.rgba[i + 2] = to_code(col.b);
      img.rgba[i + 3] = 255;
    }
  }
  return img;
}

RgbaImage solid_image(const glm::vec3& linear) {
  return RgbaImage{1, 1, {to_code(linear.r), to_code(linear.g), to_code(linear.b), 255}};
}

GlTexture upload_srgb_texture(const RgbaImage& image) {
  CHECK_EQ(image.rgba.size(), static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4);
  GlTexture tex = GlTexture::create();
  int levels = 1;
  for (int s = std::max(image.width, image.height); s > 1; s /= 2) ++levels;
  glTextureStorage2D(tex.get(), levels, GL_SRGB8_ALPHA8, image.width, image.height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(tex.get(), 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  glGenerateTextureMipmap(tex.get());
  glTextureParameteri(tex.get(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(tex.get(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tex.get(), GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTextureParameteri(tex.get(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return tex;
}

glm::vec2 thread_code_decode(ThreadMapFormat format) {
  return format == ThreadMapFormat::rgba8 ? glm::vec2(2.0f, -1.0f) : glm::vec2(1.0f, 0.0f);
}

namespace {
std::uint8_t unorm8(float x) { return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f)); }
}  // namespace

glm::vec4 stored_thread_texel(const glm::vec4& t, ThreadMapFormat format) {
  if (format == ThreadMapFormat::rgba16f) return t;  // half floats: ~1e-3 relative, below the filtering error
  const glm::vec4 enc(0.5f + 0.5f * t.x, 0.5f + 0.5f * t.y, t.z, t.w);
  glm::vec4 out;
  for (int c = 0; c < 4; ++c) out[c] = static_cast<float>(unorm8(enc[c])) / 255.0f;
  const glm::vec2 d = thread_code_decode(format);
  return {out.x * d.x + d.y, out.y * d.x + d.y, out.z, out.w};
}

GlTexture upload_thread_map(const ThreadMap& map, ThreadMapFormat format) {
  CHECK_EQ(map.texels.size(), static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height));
  GlTexture tex = GlTexture::create();
  int levels = 1;
  for (int s = std::max(map.width, map.height); s > 1; s /= 2) ++levels;
  if (format == ThreadMapFormat::rgba16f) {
    glTextureStorage2D(tex.get(), levels, GL_RGBA16F, map.width, map.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(tex.get(), 0, 0, 0, map.width, map.height, GL_RGBA, GL_FLOAT, map.texels.data());
  } else {
    std::vector<std::uint8_t> bytes(map.texels.size() * 4);
    for (std::size_t i = 0; i < map.texels.size(); ++i) {
      const glm::vec4& t = map.texels[i];
      bytes[4 * i + 0] = unorm8(0.5f + 0.5f * t.x);
      bytes[4 * i + 1] = unorm8(0.5f + 0.5f * t.y);
      bytes[4 * i + 2] = unorm8(t.z);
      bytes[4 * i + 3] = unorm8(t.w);
    }
    glTextureStorage2D(tex.get(), levels, GL_RGBA8, map.width, map.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(tex.get(), 0, 0, 0, map.width, map.height, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  }
  glGenerateTextureMipmap(tex.get());
  glTextureParameteri(tex.get(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTextureParameteri(tex.get(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tex.get(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(tex.get(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return tex;
}

GlTexture upload_glaze_map(int width, int height, std::span<const float> thickness_m) {
  CHECK_GT(width, 0);
  CHECK_GT(height, 0);
  GlTexture tex = GlTexture::create();
  glTextureStorage2D(tex.get(), 1, GL_R32F, width, height);
  update_glaze_map(tex, width, height, thickness_m);
  glTextureParameteri(tex.get(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(tex.get(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tex.get(), GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTextureParameteri(tex.get(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return tex;
}

void update_glaze_map(const GlTexture& texture, int width, int height, std::span<const float> thickness_m) {
  CHECK_EQ(thickness_m.size(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(texture.get(), 0, 0, 0, width, height, GL_RED, GL_FLOAT, thickness_m.data());
}

}  // namespace heritage::render
