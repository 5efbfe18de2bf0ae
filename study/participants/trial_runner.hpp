// Runs one simulated participant through one trial of one task, in simulated
// time at the servo rate, through exactly the real per-tick path: a device
// (SimulatedTouch for the multimodal arm, the mouse mapping for the visual
// arm), engine::step, the passivity controller and Safety. The participant's
// behaviour comes from its motor/perception traits (population.hpp), not
// from target numbers. The outcome holds what a real session logs: engine
// events, telemetry samples, the task metrics and the experience summary the
// questionnaire response model reads. Pure computation: no store, no threads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/event.hpp"
#include "engine/haptics/safety.hpp"
#include "engine/model.hpp"
#include "study/logger/telemetry.hpp"
#include "study/participants/population.hpp"
#include "study/session/trial_metrics.hpp"

namespace heritage::study::participants {

struct ArmConditions {
  bool haptics = false;        // force feedback through SimulatedTouch (multimodal arm)
  bool stereo = false;         // VR stereo view (else the monoscopic desktop view)
  bool passivity_control = true;
  std::string shader;          // the task material's shading model, for the response model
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
  std::vector<study::Metric> metrics;            // with their declared units (study/session/trial_metrics.hpp)
  Experience experience;
  engine::haptics::SafetyCounters safety;
  std::uint64_t ticks = 0;
  bool completed = false;      // the task ended by completion, not by its time limit
};

struct TrialSetup {
  const engine::Model* model = nullptr;
  ArmConditions arm;
  Traits traits;
  double servo_period_s = 1e-3;  // [s]
  double telemetry_rate_Hz = 100;
};

// Runs the model's task (glazing or embroidery) to its end. `rng` is the
// participant's stream for this trial.
TrialOutcome run_trial(const TrialSetup& setup, Rng& rng);

}  // namespace heritage::study::participants
