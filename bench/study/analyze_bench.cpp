// `heritage analyze` of the seed's whole study: N = 120 simulated
// participants (protocols/paper-replication.json), every measure, the
// override comparisons and the replication table. Goal (issue 15): at most
// 100 ms after the database is open. BM_AnalyseEveryMeasure times the
// analyses of the loaded data; BM_LoadAndAnalyse adds reading the database.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/check.hpp"
#include "study/dataset/replication.hpp"
#include "study/dataset/study_analysis.hpp"
#include "study/dataset/study_dataset.hpp"
#include "study/participants/simulate.hpp"
#include "study/store/study_store.hpp"

namespace {

using namespace heritage;

// Simulated once for the whole benchmark binary.
const std::filesystem::path& simulated_db() {
  static const std::filesystem::path db = [] {
    const auto dir = std::filesystem::temp_directory_path() / ("heritage-bench-analyze-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    study::participants::SimulateOptions o;
    o.protocol_path = std::filesystem::path(HERITAGE_SOURCE_DIR) / "protocols/paper-replication.json";
    o.db_path = dir / "study.db";
    o.participants = 120;
    o.jobs = static_cast<int>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));
    common::Log quiet([](const common::LogRecord&) {});
    CHECK(study::participants::simulate_study(o, quiet).ok());
    return o.db_path;
  }();
  return db;
}

std::vector<study::ReplicationClaim> claims() {
  std::ifstream in(std::filesystem::path(HERITAGE_SOURCE_DIR) / "protocols/reported/paper-replication.json");
  auto c = study::read_claims(nlohmann::json::parse(in), "paper-replication.json");
  CHECK(c.ok());
  return *c;
}

void analyse_all(const study::StudyData& data, const std::vector<study::ReplicationClaim>& cl, benchmark::State& state) {
  auto a = study::analyse_study(data, analysis::SsType::type3);
  CHECK(a.ok());
  nlohmann::json j = nlohmann::json::array();
  for (const auto& m : a->analyses) j.push_back(study::to_json(m));
  for (const auto& c : a->comparisons) j.push_back(study::to_json(c));
  for (const auto& r : study::replicate(data, cl)) j.push_back(study::to_json(r));
  benchmark::DoNotOptimize(j);
  state.counters["analyses"] = static_cast<double>(a->analyses.size());
}

void BM_AnalyseEveryMeasure(benchmark::State& state) {
  auto data = study::load_study_data(simulated_db());
  CHECK(data.ok());
  const auto cl = claims();
  for (auto _ : state) analyse_all(*data, cl, state);
  state.counters["rows"] = static_cast<double>(data->rows.size());
}
BENCHMARK(BM_AnalyseEveryMeasure)->Unit(benchmark::kMillisecond);

void BM_LoadAndAnalyse(benchmark::State& state) {
  const auto cl = claims();
  for (auto _ : state) {
    auto data = study::load_study_data(simulated_db());
    CHECK(data.ok());
    analyse_all(*data, cl, state);
  }
}
BENCHMARK(BM_LoadAndAnalyse)->Unit(benchmark::kMillisecond);

// Issue 15's goal: the database already open (store::open_study and its
// integrity check, outside the loop); each iteration reads every measure's
// rows from it and analyses them.
void BM_QueryAndAnalyseOpenDatabase(benchmark::State& state) {
  const auto cl = claims();
  auto db = study::store::open_study(simulated_db(), /*read_only=*/true);
  CHECK(db.ok());
  for (auto _ : state) {
    auto data = study::load_study_data(*db, simulated_db().string());
    CHECK(data.ok());
    analyse_all(*data, cl, state);
  }
}
BENCHMARK(BM_QueryAndAnalyseOpenDatabase)->Unit(benchmark::kMillisecond);

// Opening alone: store::open_study's integrity check of the whole file
// (issue 17 item 6), which `analyze` runs before it reads anything.
void BM_OpenStudyDatabase(benchmark::State& state) {
  for (auto _ : state) {
    auto db = study::store::open_study(simulated_db(), /*read_only=*/true);
    CHECK(db.ok());
  }
}
BENCHMARK(BM_OpenStudyDatabase)->Unit(benchmark::kMillisecond);

}  // namespace
