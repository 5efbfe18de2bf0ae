// The metrics a trial commits (Session::end_trial), computed from the engine
// state at the trial's end: the seed's TCT and error rate plus the task's
// detail (glazing: CV, coverage, thickness; embroidery: errors in mm,
// stitched targets), and the behaviour counts (camera checks, retries). One
// function for simulated participants and the live session app, so both
// write the same rows with the same units.
//
// Each task's metrics are declared once, name and unit together, in the
// tables below; trial_metrics() fills in their values in table order.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "engine/model.hpp"
#include "engine/state.hpp"
#include "study/session/session.hpp"
#include "study/store/trial_quality.hpp"

namespace heritage::study {

struct BehaviourCounts {
  int camera_checks = 0;  // camera rotations to look again
  int retries = 0;        // pushes that did not go through and were repeated
};

struct MetricSpec {
  std::string_view name;
  std::string_view unit;  // stored with the value: s, percent, mm, um, or 1 (a count or a ratio)
};

inline constexpr std::array<MetricSpec, 8> kEmbroideryMetrics{{
    {"tct_s", "s"},
    {"error_rate_percent", "percent"},
    {"mean_error_mm", "mm"},
    {"max_error_mm", "mm"},
    {"stitched", "1"},
    {"targets", "1"},
    {"camera_checks", "1"},
    {"retries", "1"},
}};

inline constexpr std::array<MetricSpec, 5> kGlazingMetrics{{
    {"tct_s", "s"},
    {"error_rate_percent", "percent"},  // the uneven share of the glaze
    {"glaze_cv", "1"},
    {"coverage_percent", "percent"},
    {"mean_thickness_um", "um"},
}};

// The quality metrics a trial commits beside its task's (the exclusion
// rules read them: study/store/trial_quality.hpp names them; the exports
// show them; the analyses of measures leave them out).
inline constexpr MetricSpec kServoOverrunsMetric{store::kServoOverrunsName, "1"};
inline constexpr MetricSpec kEndedByExperimenterMetric{store::kEndedByExperimenterName, "1"};

// servo_overruns: the ticks of the trial whose interval exceeded 1.5 servo
// periods, from the servo core's counter (ServoSnapshot::overruns) at the
// trial's end less its value at the start. Every trial commits it, live or
// simulated (under the virtual clock of a simulated trial it is a counted 0).
Metric servo_overruns_metric(std::uint64_t overruns);
// ended_by_experimenter = 1.
Metric ended_by_experimenter_metric();

// The trial's metrics with their declared units. The model must have a
// glazing or an embroidery task.
std::vector<Metric> trial_metrics(const engine::Model& model, const engine::State& state,
                                  const BehaviourCounts& behaviour);

}  // namespace heritage::study
