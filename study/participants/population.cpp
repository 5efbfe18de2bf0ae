#include "study/participants/population.hpp"

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <algorithm>
#include <cmath>

#include "common/json_reader.hpp"

namespace heritage::study::participants {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double draw(const Trait& t, Rng& rng) {
  if (t.sd <= 0) return std::max(t.min, t.mean);
  boost::random::normal_distribution<double> n(t.mean, t.sd);
  return std::max(t.min, n(rng));
}

}  // namespace

Rng participant_stream(std::uint64_t study_seed, std::uint64_t participant_index, std::uint64_t purpose) {
  return Rng(splitmix64(splitmix64(study_seed) ^ splitmix64(participant_index * 0x100000001b3ULL + purpose)));
}

common::Result<Population> parse_population(const nlohmann::json& simulation, const std::string& file) {
  Population p;
  if (simulation.is_null()) return p;
  common::JsonObject sim(simulation, file, "/simulation");
  HERITAGE_TRY(sim.expect_object());
  if (sim.has("population")) {
    auto pop = sim.object("population");
    HERITAGE_TRY(pop);
    struct Entry {
      const char* key;
      Trait* trait;
    };
    const Entry entries[] = {
        {"fitts_intercept_s", &p.fitts_intercept_s},
        {"fitts_slope_s_per_bit", &p.fitts_slope_s_per_bit},
        {"endpoint_noise_floor_mm", &p.endpoint_noise_floor_m},
        {"endpoint_noise_per_speed_ms", &p.endpoint_noise_per_speed_s},
        {"tremor_rms_mm", &p.tremor_rms_m},
        {"depth_sd_mono_mm", &p.depth_sd_mono_m},
        {"depth_sd_stereo_mm", &p.depth_sd_stereo_m},
        {"weber_fraction", &p.weber_fraction},
        {"visual_reaction_time_s", &p.visual_reaction_time_s},
        {"haptic_reaction_time_s", &p.haptic_reaction_time_s},
        {"pace_factor", &p.pace_factor},
        {"push_speed_mm_per_s", &p.push_speed_m_per_s},
        {"wheel_notch_rate_per_s", &p.wheel_notch_rate_per_s},
        {"lateral_drift_mm_per_sqrt_s", &p.lateral_drift_m_per_sqrt_s},
        {"contact_anchoring", &p.contact_anchoring},
        {"camera_check_time_s", &p.camera_check_time_s},
        {"check_propensity", &p.check_propensity},
        {"stitch_dwell_s", &p.stitch_dwell_s},
        {"glaze_gap_sd_mono_mm", &p.glaze_gap_sd_mono_m},
        {"glaze_gap_sd_stereo_mm", &p.glaze_gap_sd_stereo_m},
        {"glaze_sweep_speed_mm_per_s", &p.glaze_sweep_speed_m_per_s},
        {"tlx_bias", &p.tlx_bias},
        {"tlx_noise", &p.tlx_noise},
        {"realism_bias", &p.realism_bias},
    };
    for (const auto& e : entries) {
      if (!pop->has(e.key)) continue;
      auto t = pop->object(e.key);
      HERITAGE_TRY(t);
      const std::string key = e.key;
      // Keys in mm (and mm*s) are stored in metres (and m*s).
      const bool mm = key.find("_mm") != std::string::npos || key.find("_ms") != std::string::npos;
      const double scale = mm ? 1e-3 : 1.0;
      auto mean = t->number("mean", -1e6, 1e6);
      HERITAGE_TRY(mean);
      auto sd = t->number("sd", 0, 1e6, 0.0);
      HERITAGE_TRY(sd);
      HERITAGE_TRY(t->no_unknown_keys());
      e.trait->mean = *mean * scale;
      e.trait->sd = *sd * scale;
    }
    HERITAGE_TRY(pop->no_unknown_keys());
  }
  if (sim.has("ablation")) {
    auto ab = sim.object("ablation");
    HERITAGE_TRY(ab);
    auto hd = ab->boolean("haptic_detection", true);
    HERITAGE_TRY(hd);
    p.haptic_detection = *hd;
    auto dn = ab->number("depth_noise_scale", 0, 10, 1.0);
    HERITAGE_TRY(dn);
    p.depth_noise_scale = *dn;
    HERITAGE_TRY(ab->no_unknown_keys());
  }
  if (sim.has("fidelity")) {
    auto fi = sim.object("fidelity");
    HERITAGE_TRY(fi);
    if (fi->has("touch_substeps")) {
      // A number, so that --vary (which writes numbers) can set it; it must be whole.
      auto n = fi->number("touch_substeps", 1, 64);
      HERITAGE_TRY(n);
      if (*n != std::floor(*n))
        return common::bad_input(file, "/simulation/fidelity/touch_substeps", "must be a whole number of steps");
      p.touch_substeps = static_cast<int>(*n);
    }
    HERITAGE_TRY(fi->no_unknown_keys());
  }
  if (sim.has("notes")) (void)sim.string("notes");
  HERITAGE_TRY(sim.no_unknown_keys());
  return p;
}

Traits draw_traits(const Population& p, Rng& rng) {
  Traits t;
  t.fitts.intercept_s = draw(p.fitts_intercept_s, rng);
  t.fitts.slope_s_per_bit = draw(p.fitts_slope_s_per_bit, rng);
  t.endpoint.floor_m = draw(p.endpoint_noise_floor_m, rng);
  t.endpoint.per_speed_s = draw(p.endpoint_noise_per_speed_s, rng);
  t.tremor.amplitude_m = draw(p.tremor_rms_m, rng);
  boost::random::uniform_real_distribution<double> phase(0.0, 6.283185307179586);
  for (double& ph : t.tremor.phase_rad) ph = phase(rng);
  t.perception.depth_sd_mono_m = draw(p.depth_sd_mono_m, rng) * p.depth_noise_scale;
  t.perception.depth_sd_stereo_m = draw(p.depth_sd_stereo_m, rng) * p.depth_noise_scale;
  t.perception.weber_fraction = draw(p.weber_fraction, rng);
  t.perception.visual_reaction_time_s = draw(p.visual_reaction_time_s, rng);
  t.perception.haptic_reaction_time_s = draw(p.haptic_reaction_time_s, rng);
  t.pace_factor = draw(p.pace_factor, rng);
  t.push_speed_m_per_s = draw(p.push_speed_m_per_s, rng);
  t.wheel_notch_rate_per_s = draw(p.wheel_notch_rate_per_s, rng);
  t.lateral_drift_m_per_sqrt_s = draw(p.lateral_drift_m_per_sqrt_s, rng);
  t.contact_anchoring = std::min(1.0, draw(p.contact_anchoring, rng));
  t.camera_check_time_s = draw(p.camera_check_time_s, rng);
  t.check_propensity = draw(p.check_propensity, rng);
  t.stitch_dwell_s = draw(p.stitch_dwell_s, rng);
  t.glaze_gap_sd_mono_m = draw(p.glaze_gap_sd_mono_m, rng) * p.depth_noise_scale;
  t.glaze_gap_sd_stereo_m = draw(p.glaze_gap_sd_stereo_m, rng) * p.depth_noise_scale;
  t.glaze_sweep_speed_m_per_s = draw(p.glaze_sweep_speed_m_per_s, rng);
  t.tlx_bias = draw(p.tlx_bias, rng);
  t.tlx_noise = draw(p.tlx_noise, rng);
  t.realism_bias = draw(p.realism_bias, rng);
  t.haptic_detection = p.haptic_detection;
  t.depth_noise_scale = p.depth_noise_scale;
  return t;
}

}  // namespace heritage::study::participants
