// Runs one simulated participant through one trial of one task, in simulated
// time at the servo rate, through exactly the live session's per-tick path:
// engine::haptics::ServoCore::tick with engine::step as its step and, as the
// device, the SimulatedTouch (multimodal arm) or the mouse mapping (visual
// arm), the participant moving the hand between ticks. The participant's
// behaviour comes from its motor/perception traits (population.hpp), not
// from target numbers. The outcome holds what a real session logs: engine
// events, telemetry samples, the task metrics and the experience summary the
// questionnaire response model reads. Pure computation: no store, no threads.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/event.hpp"
#include "engine/haptics/safety.hpp"
#include "engine/model.hpp"
#include "engine/scene/shading_model.hpp"
#include "study/logger/telemetry.hpp"
#include "study/participants/population.hpp"
#include "study/session/trial_metrics.hpp"

namespace heritage::study::participants {

struct ArmConditions {
  bool haptics = false;        // force feedback through SimulatedTouch (multimodal arm)
  bool stereo = false;         // VR stereo view (else the monoscopic desktop view)
  bool passivity_control = true;
  engine::ShadingModel shader = engine::ShadingModel::cook_torrance;  // the task material's, for the response model
};

// What the participant lived through, for the questionnaire response model.
struct Experience {
  int camera_checks = 0;
  int retries = 0;             // pushes that did not go through and were repeated
  double peak_force_N = 0;     // [N] felt at the stylus
  double mean_force_N = 0;     // [N] while in contact
  double time_pressure = 0;    // TCT / time limit
  double error_fraction = 0;   // task error in [0, 1]
};

struct TrialOutcome {
  std::vector<engine::Event> events;
  std::vector<study::TelemetrySample> telemetry;  // at the protocol's rate
  std::uint64_t events_dropped = 0;              // the engine's event buffer overflowed
  std::vector<study::Metric> metrics;            // with their declared units (study/session/trial_metrics.hpp), servo_overruns last
  Experience experience;
  engine::haptics::SafetyCounters safety;
  std::uint64_t ticks = 0;
  bool completed = false;      // the task ended by completion, not by its time limit
};

// One tick of a trial as the device saw it: the participant's hand command
// before the tick and the force ServoCore sent at it.
struct TickTrace {
  glm::dvec3 hand_m{0.0};                 // [m] hand target (the mouse position in the visual arm)
  glm::dvec3 hand_velocity_m_per_s{0.0};  // [m/s]
  std::uint32_t buttons = 0;
  glm::dvec3 sent_force_N{0.0};           // [N] after passivity control and Safety
};

struct TrialSetup {
  const engine::Model* model = nullptr;
  ArmConditions arm;
  Traits traits;
  double telemetry_rate_Hz = 100;
  bool record_telemetry = true;  // false: no samples (a power-sim replicate stores none)
  std::optional<int> touch_substeps;  // the simulated Touch's integration steps per period (unset: its default)
  // When set, every tick is appended here (tests replay it through the live
  // engine). The servo period is the device's (engine/haptics/device_limits).
  std::vector<TickTrace>* trace = nullptr;
};

// Runs the model's task (glazing or embroidery) to its end. `rng` is the
// participant's stream for this trial.
TrialOutcome run_trial(const TrialSetup& setup, Rng& rng);

}  // namespace heritage::study::participants
