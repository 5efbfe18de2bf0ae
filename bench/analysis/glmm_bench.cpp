// Binomial GLMMs (issue 16 item 2) side by side with lme4::glmer in one run:
//  - BM_GlmmCbpp: cbind(incidence, size - incidence) ~ period + (1|herd) on
//    lme4's cbpp (tests/data/cbpp.csv), Laplace.
//  - BM_GlmmStitches: miss ~ mode + (1|participant) on 120 participants x 20
//    stitches (tests/data/glmm_stitches.csv), Laplace.
// Timed from the model frame to the fit with its SEs (R: glmer from the data
// frame, default control, and vcov). R is timed once through Rscript (the
// median of 5 fits); its medians are the R_s counters and R_over_ours their
// ratio to our mean. Set HERITAGE_BENCH_NO_R=1 (or have no Rscript) to skip R.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "analysis/csv.hpp"
#include "analysis/models/glmm.hpp"
#include "analysis/models/glmm_frame.hpp"

namespace {

using namespace heritage::analysis;
using namespace heritage::analysis::models;

const std::string kData = std::string(HERITAGE_SOURCE_DIR) + "/tests/data/";

// Median seconds of 5 glmer fits in R, or a negative number without R.
double r_seconds(const std::string& csv, const std::string& formula, const std::string& factors) {
  if (std::getenv("HERITAGE_BENCH_NO_R") != nullptr) return -1;
  const std::string script = (std::filesystem::temp_directory_path() / "heritage_glmm_bench.R").string();
  std::ofstream(script) << "suppressPackageStartupMessages(library(lme4))\n"
                        << "d <- read.csv('" << csv << "')\n"
                        << "for (f in strsplit('" << factors << "', ',')[[1]]) d[[f]] <- factor(d[[f]])\n"
                        << "t <- replicate(5, system.time({m <- glmer(" << formula
                        << ", data = d, family = binomial); vcov(m)})[['elapsed']])\n"
                        << "cat(median(t))\n";
  FILE* p = popen(("Rscript " + script + " 2>/dev/null").c_str(), "r");
  if (p == nullptr) return -1;
  double s = -1;
  if (std::fscanf(p, "%lf", &s) != 1) s = -1;
  return pclose(p) == 0 ? s : -1;
}

void run(benchmark::State& state, const std::string& file, const std::string& formula, const std::string& factor) {
  const std::string csv = kData + file;
  auto table = read_csv(csv);
  auto g = glmm_frame(formula, *table, factor.empty() ? std::vector<std::string>{} : std::vector<std::string>{factor}, true);
  if (!g) {
    state.SkipWithError(g.error().reason.c_str());
    return;
  }
  GlmmOptions o;
  o.weights = g->weights;
  for (auto _ : state) {
    auto fit = fit_glmm(g->frame, Family::binomial, o);
    benchmark::DoNotOptimize(fit);
  }
  static std::map<std::string, double> r_cache;
  if (!r_cache.count(file)) r_cache[file] = r_seconds(csv, formula, factor);
  const double r = r_cache[file];
  if (r > 0) {
    state.counters["R_s"] = r;
    state.counters["R_over_ours"] = benchmark::Counter(r * static_cast<double>(state.iterations()),
                                                       benchmark::Counter::kIsRate);
  }
}

void BM_GlmmCbpp(benchmark::State& state) {
  run(state, "cbpp.csv", "cbind(incidence, size - incidence) ~ period + (1|herd)", "period");
}
void BM_GlmmStitches(benchmark::State& state) { run(state, "glmm_stitches.csv", "miss ~ mode + (1|participant)", ""); }

BENCHMARK(BM_GlmmCbpp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GlmmStitches)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
