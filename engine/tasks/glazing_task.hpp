// Task 1, glazing: the seed's uniformity metric on the glaze map (the % of the
// target area whose thickness deviates from the mean by more than a
// tolerance), its coefficient of variation, coverage, and the TCT. Done when
// the covered fraction of the target area reaches the completion fraction,
// when the participant signals it (secondary button), or at the time limit.
#pragma once

#include "engine/physics/glaze_map.hpp"

namespace heritage::engine::tasks {

struct GlazingState {
  bool done = false;
  bool completed = false;  // reached coverage or was ended by the participant (not timed out)
  double tct_s = 0;        // [s]
};

struct GlazingMetrics {
  double uneven_percent = 100;   // % of target area with |t - mean| > tolerance * mean (100 when unglazed)
  double cv = 0;                 // SD / mean over the target area (0 when unglazed)
  double coverage_fraction = 0;  // target area at or above the coverage threshold, fraction
  double mean_thickness_m = 0;   // [m] area-weighted over the target area
  bool done = false;
  bool completed = false;
  double tct_s = 0;              // [s] completion time, or the elapsed time while running
};

GlazingMetrics glazing_metrics(const physics::GlazeMap& map, const physics::GlazeState& glaze,
                               const GlazingState& state, double elapsed_s);

// Per-tick completion check; returns true when the task ended at this tick.
bool update_glazing(const physics::GlazeMap& map, const physics::GlazeState& glaze, GlazingState& state,
                    bool participant_done, double time_s);

}  // namespace heritage::engine::tasks
