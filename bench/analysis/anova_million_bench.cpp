// End to end: a 1e6-row 2x2 between-subjects Type III ANOVA from a ~33 MB
// CSV generated once into /tmp (read the file, parse RFC 4180, build the
// dataset with exact-decimal or double input, fit). Issue 3's goal: <= 0.3 s
// on the 2-core CI machine (R: 5.2 s, statsmodels: 4.0 s on the same
// machine, as the issue reports). The stages are also timed separately.
// On the project's VMs most of the cost is first-touch page faults, so the
// CPU time column is the one to read when the machine is shared; run it under
// a wrapper that calls prctl(PR_SET_THP_DISABLE) to see it without the
// huge-page hint of analysis/bulk_memory.hpp.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "analysis/anova.hpp"
#include "analysis/csv.hpp"
#include "analysis/dataset.hpp"

namespace {

using namespace heritage::analysis;

const std::string& csv_path() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "heritage-anova-1e6.csv").string();
    if (std::filesystem::exists(p) && std::filesystem::file_size(p) > 32'000'000) return p;
    std::ofstream out(p, std::ios::binary);
    out << "id,mode,material,tct_s\n";
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 6.0);
    const char* modes[] = {"visual", "haptic"};
    const char* materials[] = {"ceramic", "textile"};
    char buf[96];
    for (int i = 0; i < 1'000'000; ++i) {
      const int m = i % 2, t = (i / 2) % 2;
      const double y = 45.0 + 40.0 * t - 3.0 * m - 20.0 * m * t + noise(rng);
      const int n = std::snprintf(buf, sizeof buf, "P%07d,%s,%s,%.4f\n", i, modes[m], materials[t], y);
      out.write(buf, n);
    }
    return p;
  }();
  return path;
}

void run(benchmark::State& state, NumericInput input) {
  const std::string& path = csv_path();
  state.counters["csv_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  double F = 0.0;
  for (auto _ : state) {
    auto table = read_csv(path);
    auto ds = dataset_from_csv(*table, DatasetSpec{"tct_s", "id", {"mode", "material"}, {}, input});
    auto t = between_anova(*ds, SsType::type3);
    if (!t.ok()) state.SkipWithError(t.error().message().c_str());
    else F = t->effects[2].F;
    benchmark::DoNotOptimize(F);
  }
  state.counters["F_interaction"] = F;
}

void BM_anova_1e6_end_to_end_exact(benchmark::State& s) { run(s, NumericInput::exact_decimal); }
void BM_anova_1e6_end_to_end_double(benchmark::State& s) { run(s, NumericInput::plain_double); }

void BM_stage_read_and_parse_csv(benchmark::State& state) {
  for (auto _ : state) {
    auto table = read_csv(csv_path());
    benchmark::DoNotOptimize(table);
  }
}

// The dependent variable alone (exact-decimal parse and centring, no factors).
void BM_stage_build_dataset_dv_only(benchmark::State& state) {
  auto table = read_csv(csv_path());
  for (auto _ : state) {
    auto ds = dataset_from_csv(*table, DatasetSpec{"tct_s", std::nullopt, {}, {}, NumericInput::exact_decimal});
    benchmark::DoNotOptimize(ds);
  }
}

// The same ids with a letter inside the number ("P00A0123"), which sends
// them through the string hash table instead of the numbered-id table.
void BM_stage_subject_ids_hashed(benchmark::State& state) {
  std::string text = "id,y\n";
  for (int i = 0; i < 1'000'000; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "P%02dA%04d,1\n", i / 10000, i % 10000);
    text += buf;
  }
  auto table = parse_csv(text, "ids.csv");
  for (auto _ : state) {
    auto ds = dataset_from_csv(*table, DatasetSpec{"y", "id", {}, {}, NumericInput::plain_double});
    benchmark::DoNotOptimize(ds);
  }
  state.counters["subjects"] = static_cast<double>(dataset_from_csv(*table, DatasetSpec{"y", "id", {}, {}, NumericInput::plain_double})->subject->size());
}

void BM_stage_build_dataset_exact(benchmark::State& state) {
  auto table = read_csv(csv_path());
  for (auto _ : state) {
    auto ds = dataset_from_csv(*table, DatasetSpec{"tct_s", "id", {"mode", "material"}, {}, NumericInput::exact_decimal});
    benchmark::DoNotOptimize(ds);
  }
}

// The same without the subject column: what a million distinct subject ids cost.
void BM_stage_build_dataset_exact_no_subject(benchmark::State& state) {
  auto table = read_csv(csv_path());
  for (auto _ : state) {
    auto ds = dataset_from_csv(*table, DatasetSpec{"tct_s", std::nullopt, {"mode", "material"}, {}, NumericInput::exact_decimal});
    benchmark::DoNotOptimize(ds);
  }
}

void BM_stage_fit_type3(benchmark::State& state) {
  auto table = read_csv(csv_path());
  auto ds = dataset_from_csv(*table, DatasetSpec{"tct_s", "id", {"mode", "material"}, {}, NumericInput::exact_decimal});
  for (auto _ : state) {
    auto t = between_anova(*ds, SsType::type3);
    benchmark::DoNotOptimize(t);
  }
}

BENCHMARK(BM_anova_1e6_end_to_end_exact)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_anova_1e6_end_to_end_double)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_stage_read_and_parse_csv)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_stage_build_dataset_dv_only)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_stage_subject_ids_hashed)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_stage_build_dataset_exact)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_stage_build_dataset_exact_no_subject)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_stage_fit_type3)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
