// A small simulated study of protocols/pilot-small.json (real trials, real
// telemetry), for the suites that read what a study stores.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "study/participants/simulate.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {

inline void simulate_pilot(const std::filesystem::path& db, int participants, std::uint64_t seed, common::Log& log) {
  study::participants::SimulateOptions o;
  o.protocol_path = source_dir() / "protocols/pilot-small.json";
  o.db_path = db;
  o.participants = participants;
  o.seed = seed;
  auto r = study::participants::simulate_study(o, log);
  ASSERT_TRUE(r.ok()) << r.error().message();
}

}  // namespace heritage::testing
