// The shader variant key: a small bitmask naming the shading model and the
// optional features of one compiled program, with pure constexpr filters in
// the manner of Filament's Variant.h. Only the variants a scene's materials
// use are ever compiled; a feature a material lacks is filtered out of its key
// before lookup, so it costs no program.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "engine/scene/shading_model.hpp"

namespace heritage::render {

// The project's one shading-model enum (engine/scene/shading_model.hpp).
using engine::ShadingModel;
using engine::parse_shading_model;
using engine::to_string;

struct ShaderVariant {
  using Key = std::uint16_t;
  static constexpr Key kCookTorrance = 1u << 0;
  static constexpr Key kKajiyaKay = 1u << 1;
  static constexpr Key kBlinnPhong = 1u << 2;
  static constexpr Key kModelMask = kCookTorrance | kKajiyaKay | kBlinnPhong;
  static constexpr Key kAlbedoMap = 1u << 3;     // sample an sRGB albedo texture
  static constexpr Key kTangentMap = 1u << 4;    // sample the per-texel thread map
  static constexpr Key kLinearOutput = 1u << 5;  // float target: no clamp, no sRGB
  static constexpr Key kProbe = 1u << 6;         // the per-pixel-vector test pass
  static constexpr Key kGlazeMap = 1u << 7;      // the glaze thickness layer (Cook-Torrance, Blinn-Phong)
  static constexpr Key kAllBits = 0xff;

  Key key = 0;

  constexpr bool has(Key bits) const { return (key & bits) == bits; }
  friend constexpr bool operator==(ShaderVariant, ShaderVariant) = default;
};

constexpr ShaderVariant::Key model_bit(ShadingModel model) {
  switch (model) {
    case ShadingModel::cook_torrance: return ShaderVariant::kCookTorrance;
    case ShadingModel::kajiya_kay: return ShaderVariant::kKajiyaKay;
    case ShadingModel::blinn_phong: return ShaderVariant::kBlinnPhong;
  }
  return 0;
}

// Exactly one model bit, and nothing outside the defined bits.
constexpr bool is_valid(ShaderVariant v) {
  const ShaderVariant::Key m = v.key & ShaderVariant::kModelMask;
  return (v.key & ~ShaderVariant::kAllBits) == 0 &&
         (m == ShaderVariant::kCookTorrance || m == ShaderVariant::kKajiyaKay || m == ShaderVariant::kBlinnPhong);
}

constexpr ShadingModel model_of(ShaderVariant v) {
  if (v.key & ShaderVariant::kKajiyaKay) return ShadingModel::kajiya_kay;
  if (v.key & ShaderVariant::kBlinnPhong) return ShadingModel::blinn_phong;
  return ShadingModel::cook_torrance;
}

// What a material actually has; features it lacks are filtered out.
struct MaterialFeatures {
  bool albedo_map = false;
  bool thread_map = false;
  bool glaze_map = false;  // a glaze thickness texture (the vase body in a glazing scene)
};

// Drops the bits a material does not use. The probe pass reads its inputs
// from textures of its own and never samples the material's maps (its glaze
// bit means "apply the glaze term to the probe's coverage input"). Kajiya-Kay
// has no body albedo for a glaze to cover, so it never takes the glaze bit.
// Pure and constexpr, so the filtering itself is tested at compile time.
constexpr ShaderVariant filter_variant(ShaderVariant v, MaterialFeatures features) {
  ShaderVariant::Key key = v.key;
  if (!features.albedo_map || (key & ShaderVariant::kProbe)) key &= ~ShaderVariant::kAlbedoMap;
  if (!features.thread_map || (key & ShaderVariant::kProbe)) key &= ~ShaderVariant::kTangentMap;
  if ((!features.glaze_map && !(key & ShaderVariant::kProbe)) || (key & ShaderVariant::kKajiyaKay))
    key &= ~ShaderVariant::kGlazeMap;
  return ShaderVariant{key};
}

constexpr ShaderVariant make_variant(ShadingModel model, MaterialFeatures features, bool linear_output = false) {
  ShaderVariant::Key key = model_bit(model) | ShaderVariant::kAlbedoMap | ShaderVariant::kTangentMap |
                           ShaderVariant::kGlazeMap;
  if (linear_output) key |= ShaderVariant::kLinearOutput;
  return filter_variant(ShaderVariant{key}, features);
}

constexpr ShaderVariant make_probe_variant(ShadingModel model, bool linear_output, bool glaze = false) {
  const ShaderVariant::Key key = model_bit(model) | ShaderVariant::kProbe |
                                 (linear_output ? ShaderVariant::kLinearOutput : 0) |
                                 (glaze ? ShaderVariant::kGlazeMap : 0);
  return filter_variant(ShaderVariant{key}, {});
}

// The GLSL #define lines for a variant, e.g. "#define KAJIYA_KAY\n#define TANGENT_MAP\n".
std::string variant_defines(ShaderVariant v);
// A short readable name, e.g. "kajiya_kay+tangent_map".
std::string variant_name(ShaderVariant v);

}  // namespace heritage::render
