// The closed set of simulation effects a scene can call for, as a small
// bitmask (in the manner of Filament's shader Variant). A Model builds only
// the effects in its set: an absent effect has no state, no per-tick work and
// no shader variant. This header is the vocabulary; engine/model.hpp decides.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace heritage::engine {

enum class Effect : std::uint32_t {
  rigid_contact = 1u << 0,        // Eq. (3) penalty/proxy contact on the vase
  puncture = 1u << 1,             // Eqs. (4)-(6) three-phase needle puncture
  fabric_deformation = 1u << 2,   // local displacement field of the fabric patch
  glaze_deposition = 1u << 3,     // texture-space glaze thickness map
  shading_cook_torrance = 1u << 4,  // Eq. (1), isotropic dielectric (porcelain)
  shading_kajiya_kay = 1u << 5,     // Eq. (2), tangent-based anisotropic (silk)
  shading_blinn_phong = 1u << 6,    // the ablation baseline
};

inline constexpr std::array<Effect, 7> all_effects{
    Effect::rigid_contact,         Effect::puncture,           Effect::fabric_deformation,
    Effect::glaze_deposition,      Effect::shading_cook_torrance, Effect::shading_kajiya_kay,
    Effect::shading_blinn_phong};

// The name a scene file uses: "rigid_contact", ..., "shading:kajiya_kay".
constexpr std::string_view effect_name(Effect e) {
  switch (e) {
    case Effect::rigid_contact: return "rigid_contact";
    case Effect::puncture: return "puncture";
    case Effect::fabric_deformation: return "fabric_deformation";
    case Effect::glaze_deposition: return "glaze_deposition";
    case Effect::shading_cook_torrance: return "shading:cook_torrance";
    case Effect::shading_kajiya_kay: return "shading:kajiya_kay";
    case Effect::shading_blinn_phong: return "shading:blinn_phong";
  }
  return "?";
}

constexpr std::optional<Effect> parse_effect(std::string_view name) {
  for (Effect e : all_effects)
    if (effect_name(e) == name) return e;
  return std::nullopt;
}

// A set of effects; a value type with constexpr set operations.
class EffectSet {
 public:
  constexpr EffectSet() = default;
  constexpr EffectSet(std::initializer_list<Effect> effects) {
    for (Effect e : effects) bits_ |= static_cast<std::uint32_t>(e);
  }
  static constexpr EffectSet from_bits(std::uint32_t bits) {
    EffectSet s;
    s.bits_ = bits & all_bits();
    return s;
  }

  constexpr bool has(Effect e) const { return (bits_ & static_cast<std::uint32_t>(e)) != 0; }
  constexpr EffectSet with(Effect e) const { return from_bits(bits_ | static_cast<std::uint32_t>(e)); }
  constexpr EffectSet without(Effect e) const { return from_bits(bits_ & ~static_cast<std::uint32_t>(e)); }
  constexpr bool contains(EffectSet other) const { return (bits_ & other.bits_) == other.bits_; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr std::uint32_t bits() const { return bits_; }
  constexpr int size() const {
    int n = 0;
    for (std::uint32_t b = bits_; b != 0; b &= b - 1) ++n;
    return n;
  }
  constexpr EffectSet operator|(EffectSet o) const { return from_bits(bits_ | o.bits_); }
  constexpr EffectSet operator&(EffectSet o) const { return from_bits(bits_ & o.bits_); }
  constexpr bool operator==(const EffectSet&) const = default;

  // The shading effects only (what the renderer compiles variants for).
  constexpr EffectSet shading() const {
    return *this & EffectSet{Effect::shading_cook_torrance, Effect::shading_kajiya_kay, Effect::shading_blinn_phong};
  }
  // The effects that cost the haptic thread state and per-tick work.
  constexpr EffectSet simulated() const {
    return *this & EffectSet{Effect::rigid_contact, Effect::puncture, Effect::fabric_deformation,
                             Effect::glaze_deposition};
  }

  // Names in the canonical order of all_effects, joined by ", ".
  std::string to_string() const {
    std::string out;
    for (Effect e : all_effects) {
      if (!has(e)) continue;
      if (!out.empty()) out += ", ";
      out += effect_name(e);
    }
    return out;
  }

 private:
  static constexpr std::uint32_t all_bits() { return (1u << all_effects.size()) - 1u; }
  std::uint32_t bits_ = 0;
};

}  // namespace heritage::engine
