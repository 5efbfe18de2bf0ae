#include "engine/render/brdf_probe.hpp"

#include "engine/render/offscreen_target.hpp"

namespace heritage::render {

common::Result<std::vector<glm::vec3>> run_probe(ShaderCache& cache, const MaterialShading& shading,
                                                 const LightSetup& light, const std::vector<ProbeInput>& inputs,
                                                 int width_px, bool linear_output, const brdf::GlazeLayer* glaze) {
  CHECK(glaze == nullptr || model_of(shading) != ShadingModel::kajiya_kay);
  CHECK_GT(width_px, 0);
  CHECK(!inputs.empty());
  const int height_px = static_cast<int>((inputs.size() + static_cast<std::size_t>(width_px) - 1) /
                                         static_cast<std::size_t>(width_px));
  const std::size_t texels = static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px);
  std::vector<glm::vec4> n(texels), v(texels), l(texels), t(texels), code(texels);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    n[i] = glm::vec4(inputs[i].n, 0.0f);
    v[i] = glm::vec4(inputs[i].v, 0.0f);
    l[i] = glm::vec4(inputs[i].l, 0.0f);
    t[i] = glm::vec4(inputs[i].tangent, 0.0f);
    code[i] = glm::vec4(inputs[i].code, inputs[i].shade, inputs[i].glaze_thickness_m);
  }
  auto program = cache.get(make_probe_variant(model_of(shading), linear_output, glaze != nullptr));
  HERITAGE_TRY(program);
  const ShaderProgram& p = **program;
  std::vector<GlTexture> textures;
  const char* names[] = {"u_probe_n", "u_probe_v", "u_probe_l", "u_probe_t", "u_probe_code"};
  const std::vector<glm::vec4>* data[] = {&n, &v, &l, &t, &code};
  for (int k = 0; k < 5; ++k) {
    GlTexture tex = GlTexture::create();
    glTextureStorage2D(tex.get(), 1, GL_RGBA32F, width_px, height_px);
    glTextureSubImage2D(tex.get(), 0, 0, 0, width_px, height_px, GL_RGBA, GL_FLOAT, data[k]->data());
    glBindTextureUnit(static_cast<GLuint>(k), tex.get());
    p.set(names[k], k);
    textures.push_back(std::move(tex));
  }
  set_material_uniforms(p, shading, light);
  if (glaze) set_glaze_uniforms(p, *glaze);
  set_light_uniforms(p, light);
  OffscreenTarget target(width_px, height_px, linear_output ? ColorFormat::rgba32f : ColorFormat::rgba8);
  target.bind();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  GlVertexArray empty = GlVertexArray::create();
  glBindVertexArray(empty.get());
  p.use();
  glDrawArrays(GL_TRIANGLES, 0, 3);
  // Readback rows come top first; probe texel (x, y) sits at row height-1-y.
  std::vector<glm::vec3> out(inputs.size());
  if (linear_output) {
    const std::vector<float> px = target.read_rgba32f();
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::size_t x = i % static_cast<std::size_t>(width_px), y = i / static_cast<std::size_t>(width_px);
      const std::size_t row = static_cast<std::size_t>(height_px) - 1 - y;
      const float* c = &px[(row * static_cast<std::size_t>(width_px) + x) * 4];
      out[i] = {c[0], c[1], c[2]};
    }
  } else {
    const std::vector<std::uint8_t> px = target.read_rgba8();
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::size_t x = i % static_cast<std::size_t>(width_px), y = i / static_cast<std::size_t>(width_px);
      const std::size_t row = static_cast<std::size_t>(height_px) - 1 - y;
      const std::uint8_t* c = &px[(row * static_cast<std::size_t>(width_px) + x) * 4];
      out[i] = glm::vec3(c[0], c[1], c[2]) / 255.0f;
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return out;
}

glm::vec3 reference_probe(const MaterialShading& shading, const LightSetup& light, const ProbeInput& in,
                          const brdf::GlazeLayer* glaze) {
  const float g = glaze ? brdf::glaze_coverage(in.glaze_thickness_m, brdf::inv_full_thickness_per_m(*glaze)) : 0.0f;
  if (const auto* ct = std::get_if<brdf::CookTorrance>(&shading)) {
    if (glaze)
      return brdf::shade_cook_torrance(in.n, in.v, in.l, brdf::glazed(*ct, *glaze, g),
                                       brdf::glazed_albedo(ct->albedo * in.shade, *glaze, g), light.color,
                                       light.env_sky, light.env_ground);
    // Folded once, as set_material_uniforms does for the plain variant.
    return brdf::shade_cook_torrance(in.n, in.v, in.l,
                                     brdf::cook_torrance_terms(*ct, light.color, light.env_sky, light.env_ground),
                                     glm::vec3(in.shade));
  }
  if (const auto* kk = std::get_if<brdf::KajiyaKay>(&shading)) {
    const glm::vec3 t = brdf::thread_tangent(in.n, in.tangent, brdf::decode_thread_tangent(in.code));
    return brdf::shade_kajiya_kay(in.n, in.v, in.l, t, brdf::kajiya_kay_terms(*kk, light.color), in.shade);
  }
  const auto& bp = std::get<brdf::BlinnPhong>(shading);
  if (glaze)
    return brdf::shade_blinn_phong(in.n, in.v, in.l, brdf::glazed(bp, glm::vec3(in.shade), *glaze, g), glm::vec3(1.0f),
                                   light.color);
  return brdf::shade_blinn_phong(in.n, in.v, in.l, bp, glm::vec3(in.shade), light.color);
}

}  // namespace heritage::render
