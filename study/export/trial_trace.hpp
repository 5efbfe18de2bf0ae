// One trial's stored traces, put together for the plots of `heritage plot
// trial`: its telemetry (decoded), the time span of each puncture's three
// phases (Eqs. 4-6), and for glazing the thickness map.
//   Phases come from the stored events and the scene's puncture parameters:
//   deformation (Eq. 4) from the last telemetry sample at or above the fabric
//   plane before the `puncture` event, yield (Eq. 5, the pop) from that event
//   for drop_time_s, friction (Eq. 6) from then (at once on a re-entry, which
//   has no yield) to the next `hole_exit` event (or the trial's end).
//   The glaze map is not stored: it is replayed through engine::step from
//   the telemetry, positions interpolated linearly to the 1 kHz servo rate,
//   so it approximates the session's map; the replayed CV is reported beside
//   the stored glaze_cv.
// The scene is the task's, built from the study's protocol snapshot with the
// trial's shader override (study/protocol/scene_overrides.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "engine/scene/scene.hpp"
#include "study/logger/telemetry.hpp"
#include "study/store/database.hpp"
#include "study/store/recordings.hpp"

namespace heritage::study {

struct PuncturePhases {
  double deformation_s = 0;  // [s] trial time each phase begins
  double yield_s = 0;
  double friction_s = 0;
  double exit_s = 0;         // [s] the needle left the fabric (or the trial ended)
  bool reentry = false;      // through an existing hole: no deformation or yield
  double pop_force_N = 0;    // [N] as the event reports it (0 on re-entry)
};

struct GlazeReplay {
  int width = 0, height = 0;         // texels around the vase x along the profile arc
  std::vector<double> thickness_m;   // [m] row-major, row 0 at the base
  double target_band_begin = 0, target_band_end = 1;  // arc fractions of the target area
  double replay_cv = 0;              // of the replayed map
  std::optional<double> stored_cv;   // the trial's stored glaze_cv
};

struct TrialTrace {
  store::TelemetryTrial trial;
  StoredTrialTelemetry telemetry;
  std::optional<engine::HoopSpec> hoop;  // embroidery: the fabric plane and Eqs. (4)-(6)'s parameters
  std::vector<PuncturePhases> punctures;
  std::optional<GlazeReplay> glaze;

  // [m] tip depth below the fabric plane of sample i (embroidery only).
  double depth_m(std::size_t i) const { return hoop->center_m.y - telemetry.samples[i].position_m.y; }
  // The sample's force as the engine commanded it, or as sent where the chunk lacks it.
  const glm::dvec3& force_N(std::size_t i) const {
    return telemetry.has_force_commanded[i] ? telemetry.samples[i].force_commanded_N : telemetry.samples[i].force_sent_N;
  }
};

// The trial of `participant_code` in `task`: trial_index's last attempt, or
// by default the first completed counted trial (else the first with
// telemetry). Bad input naming the field when there is none.
common::Result<TrialTrace> load_trial_trace(store::Database& db, const std::string& participant_code,
                                            const std::string& task, std::optional<int> trial_index);

}  // namespace heritage::study
