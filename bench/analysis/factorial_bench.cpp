// The general factorial ANOVA (analysis/anova.hpp) on mixed designs the
// size of HCI studies and larger: treatment (3) x gender (2) between,
// phase (3) x hour (5) within as in afex's obk.long, with 16 to 4,800
// subjects, Type III with Mauchly/GG/HF for the three within terms. The
// dataset is built once; only factorial_anova is timed. Goal: the N = 120
// study's analysis of every measure in <= 100 ms (issue 15), so one design
// of a few hundred subjects must take well under a millisecond per measure.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "analysis/anova.hpp"
#include "analysis/dataset.hpp"

namespace {

using namespace heritage::analysis;

Dataset mixed_dataset(int subjects) {
  std::mt19937_64 rng(15);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<std::string> id, treatment, gender, phase, hour;
  Dataset ds;
  ds.source = "generated";
  ds.dv_name = "value";
  const char* treatments[] = {"A", "B", "control"};
  const char* genders[] = {"F", "M"};
  const char* phases[] = {"fup", "post", "pre"};
  for (int s = 0; s < subjects; ++s) {
    const double level = 2.0 * noise(rng);
    for (int p = 0; p < 3; ++p)
      for (int h = 0; h < 5; ++h) {
        id.push_back(std::to_string(s));
        treatment.push_back(treatments[s % 3]);
        gender.push_back(genders[(s / 3) % 2]);
        phase.push_back(phases[p]);
        hour.push_back(std::to_string(h + 1));
        ds.dv.push_back(5.0 + level + 0.5 * (s % 3) * p + 0.3 * h + (1.0 + 0.2 * h) * noise(rng));
        ds.lines.push_back(0);
      }
  }
  ds.between = {make_factor("treatment", treatment), make_factor("gender", gender)};
  ds.within = {make_factor("phase", phase), make_factor("hour", hour)};
  ds.subject = make_subject_ids("id", id);
  return ds;
}

void BM_FactorialMixedTypeThree(benchmark::State& state) {
  const Dataset ds = mixed_dataset(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto t = factorial_anova(ds, AnovaOptions{SsType::type3, {}});
    if (!t.ok()) state.SkipWithError(t.error().message().c_str());
    benchmark::DoNotOptimize(t);
  }
  state.counters["rows"] = static_cast<double>(ds.rows());
}
BENCHMARK(BM_FactorialMixedTypeThree)->Arg(16)->Arg(120)->Arg(4800)->Unit(benchmark::kMicrosecond);

}  // namespace
