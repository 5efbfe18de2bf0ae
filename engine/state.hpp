// engine::State: everything engine::step changes, sized once by make_state()
// from a Model. An effect the model lacks has an empty slot here: no memory
// and no per-tick work. The haptic servo thread owns a State; others see it
// only through a Snapshot. Warnings on the per-tick path are counted here,
// never logged or thrown (STYLE.md 4).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/device_io.hpp"
#include "engine/effect_slot.hpp"
#include "engine/event.hpp"
#include "engine/physics/fabric.hpp"
#include "engine/physics/glaze_map.hpp"
#include "engine/physics/puncture.hpp"
#include "engine/physics/rigid_contact.hpp"
#include "engine/tasks/embroidery_task.hpp"
#include "engine/tasks/glazing_task.hpp"

namespace heritage::engine {

class Model;

// Counted warnings of the per-tick path. Each tick that counts one outputs zero force.
struct StepWarnings {
  std::uint64_t nonfinite_input = 0;   // NaN/Inf position or velocity in the sample
  std::uint64_t bad_dt = 0;            // dt not finite or not > 0
  std::uint64_t nonfinite_force = 0;   // an effect produced NaN/Inf (guarded to zero)
  std::uint64_t dt_clamped = 0;        // dt longer than model.max_step_s() (a stall), integrated as that
  std::uint64_t total() const { return nonfinite_input + bad_dt + nonfinite_force; }
};

struct State {
  double time_s = 0;              // [s] simulated time since the state was made
  std::uint64_t tick = 0;         // steps taken
  bool started = false;           // the first sample has been seen
  glm::dvec3 tool_m{0.0};         // [m] last tool position
  double vase_angle_rad = 0;      // [rad] turntable angle, in [0, 2 pi)
  ForceCommand force;             // last force returned
  StepWarnings warnings;
  EventBuffer events;             // drained by the caller; fixed capacity

  EffectSlot<physics::ContactState> contact;      // rigid_contact
  EffectSlot<physics::PunctureState> puncture;    // puncture
  EffectSlot<physics::FabricState> fabric;        // fabric_deformation
  EffectSlot<physics::GlazeState> glaze;          // glaze_deposition
  EffectSlot<tasks::GlazingState> glazing;        // glazing task
  EffectSlot<tasks::EmbroideryState> embroidery;  // embroidery task
};

// Allocates every buffer the model's effects need; step() allocates nothing after this.
State make_state(const Model& model);

// Bytes the State occupies: the struct itself and every buffer its effects own.
std::size_t memory_bytes(const State& state);

// The same total, item by item ("core", "events", "contact", ...); absent effects are not listed.
struct MemoryItem {
  std::string_view name;
  std::size_t bytes = 0;
};
std::vector<MemoryItem> memory_breakdown(const State& state);

// Task metrics in the terms of the seed (nullopt-like: .done false while running).
// Only meaningful when the model has the task; CHECKs otherwise.
tasks::GlazingMetrics glazing_metrics(const Model& model, const State& state);
tasks::EmbroideryMetrics embroidery_metrics(const Model& model, const State& state);

}  // namespace heritage::engine
