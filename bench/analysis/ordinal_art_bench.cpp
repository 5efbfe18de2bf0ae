// Ordinal models and the aligned rank transform (issue 16 items 3-4), timed
// next to R in the same run: clm and clmm (Laplace) on ordinal::wine and on a
// simulated 7-point rating (120 participants x 2 modes x 20 trials, random
// intercept per participant), and the ART ANOVA of Higgins1990Table5
// (split-plot, Error(Tray)) and of a simulated split-plot (120 participants,
// one between factor of 2 levels, two within factors of 2 x 3 levels, 5
// trials a cell). R's time is measured once per benchmark with Rscript
// (system.time over repeated fits, ordinal's clm/clmm; for ART, ARTool is not
// in Debian, so R's figure is the same procedure in base R: ave() cell means,
// rank() and one aov(... + Error(subject)) per effect, which is a lower
// bound on ARTool's time) and reported as the counter R_ms; heritage's time
// is the benchmark's own. R_ms is 0 where Rscript or ordinal is missing.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "analysis/csv.hpp"
#include "analysis/models/art.hpp"
#include "analysis/models/ordinal.hpp"

namespace {

using namespace heritage::analysis;
using namespace heritage::analysis::models;

std::filesystem::path scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / "heritage-ordinal-art-bench";
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::string data_file(const char* name) { return std::string(HERITAGE_SOURCE_DIR) + "/tests/data/" + name; }

// The simulated rating: y* = 0.8 haptic + 0.3 trial/20 + u_participant + logistic noise, cut at 6 thresholds.
const std::string& rating_csv() {
  static const std::string path = [] {
    const std::string p = (scratch() / "rating.csv").string();
    std::ofstream out(p);
    out << "participant,mode,trial,rating\n";
    std::mt19937_64 rng(16);
    std::normal_distribution<double> u(0.0, 1.0);
    std::uniform_real_distribution<double> unif(1e-12, 1.0 - 1e-12);
    const double cuts[] = {-2.5, -1.5, -0.5, 0.5, 1.5, 2.5};
    for (int s = 0; s < 120; ++s) {
      const double us = u(rng);
      for (int m = 0; m < 2; ++m)
        for (int t = 0; t < 20; ++t) {
          const double q = unif(rng);
          const double ystar = 0.8 * m + 0.3 * t / 20.0 + us + std::log(q / (1 - q));
          int r = 1;
          for (double c : cuts) r += ystar > c;
          out << "P" << s << ',' << (m ? "haptic" : "visual") << ',' << t << ',' << r << '\n';
        }
    }
    return p;
  }();
  return path;
}

const std::string& splitplot_csv() {
  static const std::string path = [] {
    const std::string p = (scratch() / "splitplot.csv").string();
    std::ofstream out(p);
    out << "participant,group,mode,material,y\n";
    std::mt19937_64 rng(4);
    std::lognormal_distribution<double> noise(0.0, 0.5);
    std::normal_distribution<double> u(0.0, 0.3);
    for (int s = 0; s < 120; ++s) {
      const double us = u(rng);
      for (int m = 0; m < 2; ++m)
        for (int k = 0; k < 3; ++k)
          for (int rep = 0; rep < 5; ++rep)
            out << "P" << s << ',' << (s % 2 ? "b" : "a") << ',' << (m ? "haptic" : "visual") << ",mat" << k << ','
                << std::exp(us + 0.2 * m + 0.1 * k + 0.1 * (s % 2) * m) * noise(rng) << '\n';
    }
    return p;
  }();
  return path;
}

// Runs one R expression `reps` times under system.time; returns ms per fit.
double r_ms(const std::string& setup, const std::string& fit, int reps) {
  static std::map<std::string, double> cache;
  const std::string key = setup + fit;
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const auto script = scratch() / "time.R";
  {
    std::ofstream s(script);
    s << "suppressPackageStartupMessages(library(ordinal))\n"
      << setup << "\ninvisible(" << fit << ")\n"
      << "t <- system.time(for (i in 1:" << reps << ") " << fit << ")[[\"elapsed\"]]\n"
      << "cat(sprintf('%.6f\\n', 1000 * t / " << reps << "))\n";
  }
  double ms = 0.0;
  if (FILE* p = popen(("Rscript " + script.string() + " 2>/dev/null").c_str(), "r")) {
    if (std::fscanf(p, "%lf", &ms) != 1) ms = 0.0;
    pclose(p);
  }
  cache[key] = ms;
  return ms;
}

const char* kArtR = R"R(
art_base <- function(d, f, subj) {
  y <- d$y; fs <- d[f]; full <- ave(y, fs, FUN = mean); g <- mean(y)
  terms <- attr(terms(as.formula(paste("~", paste(f, collapse = "*")))), "term.labels")
  for (tm in terms) {
    v <- strsplit(tm, ":")[[1]]; est <- 0
    for (k in 0:length(v)) for (s in if (k == 0) list(character(0)) else combn(v, k, simplify = FALSE)) {
      m <- if (length(s) == 0) g else ave(y, d[s], FUN = mean)
      est <- est + (-1)^(length(v) - length(s)) * m
    }
    d$r <- rank(round(y - full + est, 8))
    summary(aov(as.formula(paste("r ~", paste(f, collapse = "*"), "+ Error(", subj, ")")), data = d))
  }
})R";

OrdinalData ordinal_from_csv(const std::string& file, bool wine) {
  auto t = read_csv(file);
  OrdinalData d;
  d.source = file;
  d.response = "rating";
  const size_t n = t->rows();
  d.categories = wine ? std::vector<std::string>{"1", "2", "3", "4", "5"}
                      : std::vector<std::string>{"1", "2", "3", "4", "5", "6", "7"};
  d.X.resize(static_cast<Eigen::Index>(n), 2);
  d.coefficient_names = wine ? std::vector<std::string>{"tempwarm", "contactyes"}
                             : std::vector<std::string>{"modevisual", "trial"};
  const size_t g = *t->column(wine ? "judge" : "participant"), r = *t->column("rating");
  std::map<std::string, std::uint32_t> groups;
  for (size_t i = 0; i < n; ++i) {
    d.y.push_back(static_cast<std::uint32_t>(std::stoi(std::string(t->cell(i, r))) - 1));
    const auto ii = static_cast<Eigen::Index>(i);
    if (wine) {
      d.X(ii, 0) = t->cell(i, *t->column("temp")) == "warm";
      d.X(ii, 1) = t->cell(i, *t->column("contact")) == "yes";
    } else {
      d.X(ii, 0) = t->cell(i, *t->column("mode")) == "visual";
      d.X(ii, 1) = std::stod(std::string(t->cell(i, *t->column("trial"))));
    }
    auto [it, fresh] = groups.emplace(std::string(t->cell(i, g)), static_cast<std::uint32_t>(groups.size()));
    if (fresh) d.group_levels.push_back(it->first);
    d.group.push_back(it->second);
  }
  return d;
}

void BM_ClmWine(benchmark::State& state) {
  const OrdinalData d = ordinal_from_csv(data_file("wine.csv"), true);
  for (auto _ : state) benchmark::DoNotOptimize(fit_clm(d, Link::logit));
  state.counters["R_ms"] = r_ms("data(wine)", "clm(rating ~ temp + contact, data = wine)", 200);
}
BENCHMARK(BM_ClmWine)->Unit(benchmark::kMillisecond);

void BM_ClmmWine(benchmark::State& state) {
  const OrdinalData d = ordinal_from_csv(data_file("wine.csv"), true);
  for (auto _ : state) benchmark::DoNotOptimize(fit_clmm(d, Link::logit));
  state.counters["R_ms"] = r_ms("data(wine)", "clmm(rating ~ temp + contact + (1|judge), data = wine)", 20);
}
BENCHMARK(BM_ClmmWine)->Unit(benchmark::kMillisecond);

void BM_ClmRating4800(benchmark::State& state) {
  const OrdinalData d = ordinal_from_csv(rating_csv(), false);
  for (auto _ : state) benchmark::DoNotOptimize(fit_clm(d, Link::logit));
  state.counters["R_ms"] = r_ms("d <- read.csv('" + rating_csv() + "'); d$rating <- factor(d$rating, ordered = TRUE)",
                                "clm(rating ~ mode + trial, data = d)", 20);
}
BENCHMARK(BM_ClmRating4800)->Unit(benchmark::kMillisecond);

void BM_ClmmRating4800(benchmark::State& state) {
  const OrdinalData d = ordinal_from_csv(rating_csv(), false);
  int evaluations = 0;
  for (auto _ : state) evaluations = fit_clmm(d, Link::logit)->iterations;
  state.counters["laplace_evals"] = evaluations;
  state.counters["R_ms"] = r_ms("d <- read.csv('" + rating_csv() + "'); d$rating <- factor(d$rating, ordered = TRUE)",
                                "clmm(rating ~ mode + trial + (1|participant), data = d)", 3);
}
BENCHMARK(BM_ClmmRating4800)->Unit(benchmark::kMillisecond);

ArtData art_from_csv(const std::string& file, const ArtSpec& spec) {
  auto t = read_csv(file);
  return *art_data_from_csv(*t, spec);
}

void BM_ArtHiggins(benchmark::State& state) {
  const ArtData d = art_from_csv(data_file("higgins1990_table5.csv"),
                                 ArtSpec{"DryMatter", "Tray", {"Moisture"}, {"Fertilizer"}});
  for (auto _ : state) benchmark::DoNotOptimize(art_anova(d));
  state.counters["R_ms"] = r_ms(std::string(kArtR) + "\nd <- read.csv('" + data_file("higgins1990_table5.csv") +
                                    "'); d$y <- d$DryMatter; for (v in c('Tray','Moisture','Fertilizer')) d[[v]] <- factor(d[[v]])",
                                "art_base(d, c('Moisture', 'Fertilizer'), 'Tray')", 50);
}
BENCHMARK(BM_ArtHiggins)->Unit(benchmark::kMillisecond);

void BM_ArtSplitPlot3600(benchmark::State& state) {
  const ArtData d = art_from_csv(splitplot_csv(), ArtSpec{"y", "participant", {"group"}, {"mode", "material"}});
  for (auto _ : state) benchmark::DoNotOptimize(art_anova(d));
  state.counters["R_ms"] = r_ms(std::string(kArtR) + "\nd <- read.csv('" + splitplot_csv() +
                                    "'); for (v in c('participant','group','mode','material')) d[[v]] <- factor(d[[v]])",
                                "art_base(d, c('group', 'mode', 'material'), 'participant')", 3);
}
BENCHMARK(BM_ArtSplitPlot3600)->Unit(benchmark::kMillisecond);

}  // namespace
