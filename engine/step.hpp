// engine::step: one tick of the simulation, from a device sample to a force
// command. The same function runs under the 1 kHz servo loop and under the
// virtual clock of simulated participants. It is deterministic, never
// allocates, locks, logs or throws: a non-finite sample or dt yields zero force
// and a counted warning in state.warnings. Events of the tick are appended to
// state.events (the caller drains them).
#pragma once

#include "engine/device_io.hpp"
#include "engine/model.hpp"
#include "engine/state.hpp"

namespace heritage::engine {

// Button bits of DeviceSample::buttons that step() reads.
inline constexpr std::uint32_t button_done = 1u << 1;  // secondary: the participant says the task is done

// Advances the state by dt seconds (the sample's time is not used for integration).
ForceCommand step(const Model& model, State& state, const DeviceSample& sample, double dt_s);

}  // namespace heritage::engine
