// Accuracy against time on NIST StRD SmLs09 (18009 observations, 13 constant
// leading digits): naive sums, two-pass, shifted two-pass (on doubles from
// std::from_chars) and exact-decimal (parse exactly, centre, shifted
// two-pass). Each benchmark starts from the response text, so the parse is
// part of the cost. Counters: LRE of F, SS within and R^2; ns per observation.
// The shifted two-pass and exact-decimal runs are the knob decimal_parsing of
// `heritage bench report` (bench/knob.hpp): counter "error" is F's relative
// error against the certified value; the CSV reader ships exact decimal.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/decimal.hpp"
#include "analysis/oneway.hpp"
#include "bench/knob.hpp"

namespace {

using namespace heritage::analysis;

struct Data {
  std::vector<std::string> text;
  std::vector<std::uint32_t> group;
  double F = 2.00100000000000E+03, ss_within = 1.80000000000000E+02, r2 = 4.70712773465067E-01;  // certified
};

const Data& smls09() {
  static const Data d = [] {
    Data out;
    std::ifstream in(std::string(HERITAGE_SOURCE_DIR) + "/tests/data/nist-strd-anova/SmLs09.dat");
    std::string line;
    for (int i = 1; std::getline(in, line); ++i) {
      if (i < 61) continue;
      std::istringstream is(line);
      unsigned g = 0;
      std::string y;
      if (is >> g >> y) {
        out.group.push_back(g - 1);
        out.text.push_back(y);
      }
    }
    return out;
  }();
  return d;
}

// Digits of agreement, 0 when none (the naive formula even gives F < 0).
double lre(double v, double c) {
  if (v == c) return 15.0;
  const double l = -std::log10(std::fabs(v - c) / std::fabs(c));
  return std::isfinite(l) ? std::clamp(l, 0.0, 15.0) : 0.0;
}

void report(benchmark::State& state, const OneWayResult& r, const Data& d) {
  state.counters["LRE_F"] = lre(r.F, d.F);
  state.counters["LRE_SSw"] = lre(r.ss_within, d.ss_within);
  state.counters["LRE_R2"] = lre(r.r_squared, d.r2);
  state.counters["ns_per_obs"] = benchmark::Counter(static_cast<double>(state.iterations() * d.text.size()),
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

OneWayResult from_doubles(benchmark::State& state, SumAlgorithm algorithm) {
  const Data& d = smls09();
  std::vector<double> v(d.text.size());
  OneWayResult r;
  for (auto _ : state) {
    for (size_t i = 0; i < v.size(); ++i) std::from_chars(d.text[i].data(), d.text[i].data() + d.text[i].size(), v[i]);
    r = oneway_anova(v, d.group, 9, algorithm);
    benchmark::DoNotOptimize(r);
  }
  report(state, r, d);
  return r;
}

void BM_SmLs09_naive(benchmark::State& s) { from_doubles(s, SumAlgorithm::naive); }
void BM_SmLs09_two_pass(benchmark::State& s) { from_doubles(s, SumAlgorithm::two_pass); }
// The parsing knob, both settings with shifted two-pass sums; the shipped reader parses exactly.
void report_parsing(benchmark::State& state, const OneWayResult& r, const Data& d, bool exact) {
  heritage::bench::report_knob(state,
                               {.knob = "decimal_parsing", .value = exact ? "exact decimal" : "double (std::from_chars)",
                                .is_default = exact, .error_unit = "relative"},
                               std::fabs(r.F - d.F) / std::fabs(d.F));
}

void BM_SmLs09_shifted_two_pass(benchmark::State& s) {
  const OneWayResult r = from_doubles(s, SumAlgorithm::shifted_two_pass);
  report_parsing(s, r, smls09(), false);
}

void BM_SmLs09_exact_decimal(benchmark::State& state) {
  const Data& d = smls09();
  std::vector<std::optional<Decimal>> dec(d.text.size());
  OneWayResult r;
  for (auto _ : state) {
    for (size_t i = 0; i < dec.size(); ++i) dec[i] = parse_decimal(d.text[i]);
    const CentredColumn c = centre_exactly(dec);
    r = oneway_anova(c.values, d.group, 9, SumAlgorithm::shifted_two_pass);
    benchmark::DoNotOptimize(r);
  }
  report(state, r, d);
  report_parsing(state, r, d, true);
}

BENCHMARK(BM_SmLs09_naive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SmLs09_two_pass)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SmLs09_shifted_two_pass)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SmLs09_exact_decimal)->Unit(benchmark::kMicrosecond);

}  // namespace
