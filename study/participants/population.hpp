// The population a simulated participant is drawn from: each trait has a
// mean and SD (a normal truncated at a floor, or a lognormal for positive
// scale factors) given in the protocol's `simulation.population` section,
// with defaults that name their sources. draw_traits() turns a population
// and a seeded stream into one participant's fixed traits.
#pragma once

#include <boost/random/mersenne_twister.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "common/result.hpp"
#include "study/participants/motor_model.hpp"
#include "study/participants/perception_model.hpp"

namespace heritage::study::participants {

using Rng = boost::random::mt19937_64;  // Boost's distributions are fixed code: same seed, same draws, everywhere

struct Trait {
  double mean = 0;
  double sd = 0;
  double min = 0;  // draws are clamped here (a truncation floor)
};

struct Population {
  // Motor (MacKenzie 1992 for Fitts; Harris & Wolpert 1998 for endpoint noise;
  // Elble & Koller 1990 for tremor).
  Trait fitts_intercept_s{0.20, 0.04, 0.05};
  Trait fitts_slope_s_per_bit{0.15, 0.03, 0.03};
  Trait endpoint_noise_floor_m{0.15e-3, 0.04e-3, 0.0};
  Trait endpoint_noise_per_speed_s{3e-3, 0.8e-3, 0.0};
  Trait tremor_rms_m{0.08e-3, 0.02e-3, 0.0};
  // Perception (see perception_model.hpp).
  Trait depth_sd_mono_m{1.6e-3, 0.3e-3, 0.2e-3};
  Trait depth_sd_stereo_m{0.5e-3, 0.1e-3, 0.05e-3};
  Trait weber_fraction{0.08, 0.02, 0.02};
  Trait visual_reaction_time_s{0.23, 0.03, 0.12};
  Trait haptic_reaction_time_s{0.15, 0.025, 0.08};
  // Strategy and pace (assumptions of this model, calibrated in protocols/).
  Trait pace_factor{1.0, 0.12, 0.5};               // multiplies every deliberate duration
  Trait push_speed_m_per_s{6e-3, 1e-3, 1e-3};      // needle descent speed with a stylus
  Trait wheel_notch_rate_per_s{20.0, 4.0, 4.0};    // mouse-wheel scrolling rate (needle depth in the visual arm)
  Trait lateral_drift_m_per_sqrt_s{0.5e-3, 0.1e-3, 0.0};  // hand drift during a push (random walk)
  Trait contact_anchoring{0.7, 0.1, 0.0};          // fraction of drift removed while a force constrains the hand
  Trait camera_check_time_s{2.5, 0.5, 0.5};        // one camera rotation to check depth
  Trait check_propensity{1.0, 0.2, 0.1};           // scales the uncertainty at which one checks
  Trait stitch_dwell_s{0.6, 0.15, 0.0};            // deliberate pause per puncture (aiming, regrip)
  // [m] SD of the judged brush-to-glaze gap. The cue is the highlight and the
  // brush's reflection on the glaze, which both views show: stereo adds little.
  Trait glaze_gap_sd_mono_m{0.66e-3, 0.1e-3, 0.1e-3};
  Trait glaze_gap_sd_stereo_m{0.60e-3, 0.1e-3, 0.1e-3};
  Trait glaze_sweep_speed_m_per_s{2.4e-3, 0.3e-3, 0.8e-3};  // brush speed along the profile
  // Questionnaire response model (synthetic, see response_model.hpp).
  Trait tlx_bias{0.0, 8.0, -100.0};                // [TLX points] individual offset
  Trait tlx_noise{6.0, 1.0, 0.0};                  // [TLX points] per-item SD
  Trait realism_bias{0.0, 0.5, -7.0};              // [Likert points]
  bool haptic_detection = true;                    // ablation: false = no force perception (neither the contact nor the pop is felt)
  double depth_noise_scale = 1.0;                  // ablation: 0 = perfect depth perception
  // Fidelity of the simulation, not of the people: the simulated Touch's
  // integration steps per servo period (unset: SimulatedTouchParams' default).
  std::optional<int> touch_substeps;
};

// Reads `simulation.population` (every key optional, each {"mean","sd"}), the
// ablation switches `simulation.ablation.{haptic_detection,depth_noise_scale}`
// and the fidelity knob `simulation.fidelity.touch_substeps` (an integer in [1, 64]).
common::Result<Population> parse_population(const nlohmann::json& simulation, const std::string& file);

struct Traits {
  FittsLaw fitts;
  EndpointNoise endpoint;
  Tremor tremor;
  PerceptionParams perception;
  double pace_factor = 1;
  double push_speed_m_per_s = 6e-3;
  double wheel_notch_rate_per_s = 20;
  double lateral_drift_m_per_sqrt_s = 0.5e-3;
  double contact_anchoring = 0.7;
  double camera_check_time_s = 2.5;
  double check_propensity = 1;
  double stitch_dwell_s = 0.6;
  double glaze_gap_sd_mono_m = 0.66e-3;
  double glaze_gap_sd_stereo_m = 0.60e-3;
  double glaze_sweep_speed_m_per_s = 2.4e-3;
  double tlx_bias = 0;
  double tlx_noise = 6;
  double realism_bias = 0;
  bool haptic_detection = true;
  double depth_noise_scale = 1;
};

Traits draw_traits(const Population& population, Rng& rng);

// A participant's independent stream: the same (study seed, participant
// index) gives the same stream whatever thread runs it.
Rng participant_stream(std::uint64_t study_seed, std::uint64_t participant_index, std::uint64_t purpose);

}  // namespace heritage::study::participants
