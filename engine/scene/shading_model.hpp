// The shading models, named once for the whole project: the scene's
// material (engine::Shading), its effect bit (effects.hpp), the renderer's
// shader variant (render/shader_variant.hpp), a protocol's shader override
// and the simulated participants' response model all use this enum, and
// to_string() is the one spelling of a model in files, the database and
// the command line.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "engine/scene/effects.hpp"

namespace heritage::engine {

enum class ShadingModel : std::uint8_t {
  cook_torrance,  // Eq. (1), isotropic dielectric (porcelain)
  kajiya_kay,     // Eq. (2), tangent-based anisotropic (silk)
  blinn_phong,    // the ablation baseline
};

inline constexpr std::array<ShadingModel, 3> all_shading_models{ShadingModel::cook_torrance, ShadingModel::kajiya_kay,
                                                                ShadingModel::blinn_phong};

// The one spelling of each model, in the enum's order.
inline constexpr std::array<const char*, 3> kShadingModelNames{"cook_torrance", "kajiya_kay", "blinn_phong"};

constexpr const char* to_string(ShadingModel model) { return kShadingModelNames[static_cast<std::size_t>(model)]; }

constexpr std::optional<ShadingModel> shading_model_named(std::string_view name) {
  for (ShadingModel m : all_shading_models)
    if (name == to_string(m)) return m;
  return std::nullopt;
}

// "cook_torrance" etc.; false (and `out` untouched) if unknown.
constexpr bool parse_shading_model(std::string_view text, ShadingModel& out) {
  const auto m = shading_model_named(text);
  if (m) out = *m;
  return m.has_value();
}

// The effect a material of this model calls for.
constexpr Effect shading_effect(ShadingModel model) {
  constexpr std::array<Effect, 3> effects{Effect::shading_cook_torrance, Effect::shading_kajiya_kay,
                                          Effect::shading_blinn_phong};
  return effects[static_cast<std::size_t>(model)];
}

}  // namespace heritage::engine
