#include "engine/render/shader_sources.hpp"

#include <utility>

#include "common/check.hpp"

namespace heritage::render {
namespace detail {
extern const std::pair<std::string_view, std::string_view> kEmbeddedShaders[];
extern const std::size_t kEmbeddedShaderCount;
}  // namespace detail

std::string variant_defines(ShaderVariant v) {
  CHECK(is_valid(v));
  std::string out;
  out += std::string("#define ") + (model_of(v) == ShadingModel::cook_torrance ? "COOK_TORRANCE"
                                    : model_of(v) == ShadingModel::kajiya_kay  ? "KAJIYA_KAY"
                                                                               : "BLINN_PHONG") + "\n";
  if (v.has(ShaderVariant::kAlbedoMap)) out += "#define ALBEDO_MAP\n";
  if (v.has(ShaderVariant::kTangentMap)) out += "#define TANGENT_MAP\n";
  if (v.has(ShaderVariant::kLinearOutput)) out += "#define LINEAR_OUTPUT\n";
  if (v.has(ShaderVariant::kProbe)) out += "#define PROBE\n";
  if (v.has(ShaderVariant::kGlazeMap)) out += "#define GLAZE_MAP\n";
  return out;
}

std::string variant_name(ShaderVariant v) {
  std::string out = to_string(model_of(v));
  if (v.has(ShaderVariant::kAlbedoMap)) out += "+albedo_map";
  if (v.has(ShaderVariant::kTangentMap)) out += "+tangent_map";
  if (v.has(ShaderVariant::kLinearOutput)) out += "+linear_output";
  if (v.has(ShaderVariant::kProbe)) out += "+probe";
  if (v.has(ShaderVariant::kGlazeMap)) out += "+glaze_map";
  return out;
}

std::string_view shader_source(std::string_view file_name) {
  for (std::size_t i = 0; i < detail::kEmbeddedShaderCount; ++i) {
    if (detail::kEmbeddedShaders[i].first == file_name) return detail::kEmbeddedShaders[i].second;
  }
  CHECK(false && "unknown embedded shader");
  return {};
}

std::vector<std::string_view> shader_file_names() {
  std::vector<std::string_view> out;
  for (std::size_t i = 0; i < detail::kEmbeddedShaderCount; ++i) out.push_back(detail::kEmbeddedShaders[i].first);
  return out;
}

AssembledProgram assemble_program(ShaderVariant variant) {
  CHECK(is_valid(variant));
  const char* brdf = model_of(variant) == ShadingModel::cook_torrance ? "brdf_cook_torrance.glsl"
                     : model_of(variant) == ShadingModel::kajiya_kay  ? "brdf_kajiya_kay.glsl"
                                                                      : "brdf_blinn_phong.glsl";
  const bool probe = variant.has(ShaderVariant::kProbe);
  const std::string header = "#version 450 core\n" + variant_defines(variant);
  AssembledProgram out;
  // The vertex stage shares lighting.glsl's helpers (the thread frame).
  out.vertex = header + "#line 1 2\n" + std::string(shader_source("lighting.glsl")) + "#line 1 1\n" +
               std::string(shader_source(probe ? "probe.vert.glsl" : "surface.vert.glsl"));
  out.fragment = header + "#line 1 2\n" + std::string(shader_source("lighting.glsl")) + "#line 1 3\n" +
                 std::string(shader_source(brdf)) + "#line 1 4\n" +
                 std::string(shader_source(probe ? "probe.frag.glsl" : "surface.frag.glsl"));
  return out;
}

}  // namespace heritage::render
