// The simulated study the model tests share (issue 16): the paper-replication
// protocol with two trials per task (its scenes by absolute path), N = 12.
// That is the smallest study in which every model of study_models.hpp is
// fitted: with the seed's one trial per task a measure taken in one task has
// one observation per participant (no random intercept), and two
// participants per arm and stratum block keep both arms in. ctest runs each
// test in its own process, so the study is simulated once per build of the
// heritage executable and kept in the temporary folder under a name made of
// the executable's path and write time (moved into place whole, so parallel
// tests never see half a study).
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>

#include "tests/support/fixture.hpp"

namespace heritage::testing {

inline constexpr int kModelsStudyParticipants = 12;

// The database, or an empty path (and a test failure) when the simulation failed.
inline std::filesystem::path models_study_db() {
  namespace fs = std::filesystem;
  const fs::path bin = heritage_bin();
  const auto stamp = fs::last_write_time(bin).time_since_epoch().count();
  const std::string key = std::to_string(std::hash<std::string>{}(bin.string() + "@" + std::to_string(stamp)));
  const fs::path dir = fs::temp_directory_path() / ("heritage-models-study-" + key);
  if (fs::exists(dir / "study.db")) return dir / "study.db";
  const fs::path tmp = dir.string() + ".tmp" + std::to_string(::getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  std::ifstream in(source_dir() / "protocols/paper-replication.json");
  nlohmann::json protocol = nlohmann::json::parse(in);
  for (auto& task : protocol["tasks"]) {
    task["trials"] = 2;
    task["scene"] = (source_dir() / "protocols" / task["scene"].get<std::string>()).string();
  }
  std::ofstream(tmp / "protocol.json") << protocol.dump(2);
  const auto r = run_command(heritage_bin().string() + " simulate --protocol " + (tmp / "protocol.json").string() +
                             " --db " + (tmp / "study.db").string() + " --participants " +
                             std::to_string(kModelsStudyParticipants) + " --jobs 2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return {};
  std::error_code ec;
  fs::rename(tmp, dir, ec);  // fails when a parallel test got there first: use its study
  if (ec) fs::remove_all(tmp);
  return dir / "study.db";
}

}  // namespace heritage::testing
