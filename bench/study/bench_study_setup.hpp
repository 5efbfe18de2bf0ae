// Shared set-up for the study benchmarks: a throw-away study database in a
// temporary folder, created from the replication protocol with placeholder
// scene files and 100 trials per task, and one enrolled participant.
#pragma once

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "common/clock.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/protocol/loader.hpp"
#include "study/session/session.hpp"
#include "study/store/study_store.hpp"

namespace heritage::bench {

struct BenchStudy {
  std::filesystem::path dir;
  std::filesystem::path db_path;
  study::Protocol protocol;

  BenchStudy() {
    dir = std::filesystem::temp_directory_path() / ("heritage-bench-study-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "scenes");
    std::ifstream in(std::filesystem::path(HERITAGE_SOURCE_DIR) / "protocols/paper-replication.json");
    nlohmann::json j = nlohmann::json::parse(in);
    j["design"]["target_n"] = 2000;
    for (auto& t : j["tasks"]) {
      const auto name = std::filesystem::path(t["scene"].get<std::string>()).filename().string();
      std::ofstream(dir / "scenes" / name) << "{}\n";
      t["scene"] = "scenes/" + name;
      t["trials"] = 100;
    }
    std::ofstream(dir / "protocol.json") << j.dump();
    protocol = std::move(study::load_protocol(dir / "protocol.json")).value();
    db_path = dir / "bench.db";
    study::store::CreateOptions o;
    o.at_utc = common::virtual_utc(0);
    o.populate = study::populate_allocation;
    CHECK(study::store::create_study(db_path, protocol, o).ok());
  }
  ~BenchStudy() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

}  // namespace heritage::bench
