// The perception half of a simulated participant: how well they see depth
// (worse with a monoscopic desktop view than in stereo), whether they feel
// a change of force (a Weber fraction) and how fast they react to what they
// see or feel. Pure functions; noise comes from the caller's stream.
#pragma once

#include <cmath>

namespace heritage::study::participants {

struct PerceptionParams {
  // [m] SD of the judged depth of a point a reach away. Monocular cues alone
  // (a desktop view) are several times worse than stereo; McKee & Taylor
  // (2010) and Hillis et al. (2004) give stereo thresholds well under a
  // millimetre at arm's length, monocular ones of the order of millimetres.
  double depth_sd_mono_m = 1.6e-3;
  double depth_sd_stereo_m = 0.5e-3;
  // Force-change detection: Jones (1989) ~7 %, Pang, Tan & Durlach (1991) 5-10 %.
  double weber_fraction = 0.08;
  double min_detectable_force_N = 0.05;  // [N] absolute threshold near zero force
  // Simple reaction times: visual ~0.20-0.25 s, haptic (tactile/kinaesthetic)
  // ~0.15 s (Jaskowski 1996; Ng & Chan 2012).
  double visual_reaction_time_s = 0.23;
  double haptic_reaction_time_s = 0.15;
};

// True when a change from `reference_N` to `current_N` is noticeable.
inline bool force_change_detected(const PerceptionParams& p, double reference_N, double current_N) {
  const double threshold = std::fmax(p.min_detectable_force_N, p.weber_fraction * std::fabs(reference_N));
  return std::fabs(current_N - reference_N) > threshold;
}

}  // namespace heritage::study::participants
