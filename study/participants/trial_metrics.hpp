// The metrics a trial commits (Session::end_trial), computed from the engine
// state at the trial's end: the seed's TCT and error rate plus the task's
// detail (glazing: CV, coverage, thickness; embroidery: errors in mm,
// stitched targets), and the behaviour counts (camera checks, retries). One
// function for simulated participants and the live session app, so both
// write the same rows with the same units.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/model.hpp"
#include "engine/state.hpp"

namespace heritage::study::participants {

struct BehaviourCounts {
  int camera_checks = 0;  // camera rotations to look again
  int retries = 0;        // pushes that did not go through and were repeated
};

// name -> value, units in the name (tct_s, error_rate_percent, ...). The
// model must have a glazing or an embroidery task.
std::vector<std::pair<std::string, double>> trial_metrics(const engine::Model& model, const engine::State& state,
                                                          const BehaviourCounts& behaviour);

// The unit stored with a metric, read from its name's suffix (s, percent, mm, um, else 1).
std::string metric_unit(const std::string& metric);

}  // namespace heritage::study::participants
