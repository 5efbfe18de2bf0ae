// The simulated study the model tests share (issue 16): the paper-replication
// protocol with two trials per task, N = 12. That is the smallest study in
// which every model of study_models.hpp is fitted: with the seed's one trial
// per task a measure taken in one task has one observation per participant
// (no random intercept), and two participants per arm and stratum block keep
// both arms in. Simulated once per build (tests/support/simulated_study.hpp).
#pragma once

#include "tests/support/simulated_study.hpp"

namespace heritage::testing {

inline constexpr int kModelsStudyParticipants = 12;

// The database, or an empty path (and a test failure) when the simulation failed.
inline std::filesystem::path models_study_db() {
  return simulated_study_db({"models-n12-2trials", kModelsStudyParticipants, [](nlohmann::json& protocol) {
                               for (auto& task : protocol["tasks"]) task["trials"] = 2;
                             }});
}

}  // namespace heritage::testing
