// Simulated studies shared by the tests that analyse one: a variant of
// protocols/paper-replication.json (its scenes by absolute path) simulated
// once per build of the heritage executable and kept in the temporary
// folder, because ctest runs each test in its own process. The cache key is
// the spec's name, the executable's path and its write time; the first
// process simulates under an exclusive lock while the others wait, and the
// study is moved into place whole. Studies of earlier builds go after a day.
// The cached database is shared: a test that writes to a study (an export
// appends an audit row) copies it first (copy_simulated_study).
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "tests/support/fixture.hpp"

namespace heritage::testing {

struct SimulatedStudySpec {
  std::string name;  // part of the cache key, e.g. "paper-replication-n120"
  int participants = 0;
  std::function<void(nlohmann::json&)> adapt;  // changes to the protocol (may be empty)
};

// The cached database, or an empty path (and a test failure) when the simulation failed.
inline std::filesystem::path simulated_study_db(const SimulatedStudySpec& spec) {
  namespace fs = std::filesystem;
  const fs::path bin = heritage_bin();
  const auto stamp = fs::last_write_time(bin).time_since_epoch().count();
  const std::string key = std::to_string(std::hash<std::string>{}(spec.name + "|" + bin.string() + "@" + std::to_string(stamp)));
  const fs::path dir = fs::temp_directory_path() / ("heritage-simulated-" + spec.name + "-" + key);
  if (fs::exists(dir / "study.db")) return dir / "study.db";

  // One process simulates; the others wait for it here and then find the study.
  const fs::path lock_path = dir.string() + ".lock";
  const int lock = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
  if (lock >= 0) ::flock(lock, LOCK_EX);
  struct Unlock {
    int fd;
    ~Unlock() {
      if (fd >= 0) ::close(fd);  // releases the lock
    }
  } unlock{lock};
  if (fs::exists(dir / "study.db")) return dir / "study.db";

  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec))
    if (e.path().filename().string().rfind("heritage-simulated-", 0) == 0 &&
        fs::last_write_time(e.path(), ec) < fs::file_time_type::clock::now() - std::chrono::hours(24))
      fs::remove_all(e.path(), ec);
  const fs::path tmp = dir.string() + ".tmp" + std::to_string(::getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  std::ifstream in(source_dir() / "protocols/paper-replication.json");
  nlohmann::json protocol = nlohmann::json::parse(in);
  for (auto& task : protocol["tasks"])
    task["scene"] = (source_dir() / "protocols" / task["scene"].get<std::string>()).string();
  if (spec.adapt) spec.adapt(protocol);
  std::ofstream(tmp / "protocol.json") << protocol.dump(2);
  const auto r = run_command(heritage_bin().string() + " simulate --protocol " + (tmp / "protocol.json").string() +
                             " --db " + (tmp / "study.db").string() + " --participants " +
                             std::to_string(spec.participants) + " --jobs 2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) {
    fs::remove_all(tmp, ec);
    return {};
  }
  fs::rename(tmp, dir, ec);
  if (ec) fs::remove_all(tmp, ec);
  return dir / "study.db";
}

// A private copy of a cached study in `into` (created), for a test that writes to it.
inline std::filesystem::path copy_simulated_study(const std::filesystem::path& db, const std::filesystem::path& into) {
  std::filesystem::create_directories(into);
  const auto copy = into / "study.db";
  std::filesystem::copy_file(db, copy, std::filesystem::copy_options::overwrite_existing);
  return copy;
}

}  // namespace heritage::testing
