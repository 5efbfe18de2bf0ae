// The cost of exact-decimal input: parse 1e6 numeric strings with
// std::from_chars (double), with parse_decimal, and with parse_decimal plus
// the per-column exact centring and the one rounding to double. Issue 3's
// goal: exact-decimal at most 2x from_chars. Counter: ns per value.
#include <benchmark/benchmark.h>

#include <charconv>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "analysis/decimal.hpp"

namespace {

using namespace heritage::analysis;

// Values like a TCT column ("45.2371") or a NIST column ("1000000000000.4").
const std::vector<std::string>& values(int kind) {
  static std::vector<std::string> v[2];
  if (v[kind].empty()) {
    std::mt19937_64 rng(42);
    std::uniform_int_distribution<int> d(0, 999999);
    char buf[64];
    for (int i = 0; i < 1000000; ++i) {
      if (kind == 0) std::snprintf(buf, sizeof buf, "%d.%04d", 20 + d(rng) % 100, d(rng) % 10000);
      else std::snprintf(buf, sizeof buf, "1000000000000.%d", d(rng) % 10);
      v[kind].emplace_back(buf);
    }
  }
  return v[kind];
}

void per_value(benchmark::State& state, size_t n) {
  state.counters["ns_per_value"] =
      benchmark::Counter(static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_from_chars_double(benchmark::State& state) {
  const auto& v = values(static_cast<int>(state.range(0)));
  std::vector<double> out(v.size());
  for (auto _ : state) {
    for (size_t i = 0; i < v.size(); ++i) std::from_chars(v[i].data(), v[i].data() + v[i].size(), out[i]);
    benchmark::DoNotOptimize(out.data());
  }
  per_value(state, v.size());
}

void BM_parse_decimal(benchmark::State& state) {
  const auto& v = values(static_cast<int>(state.range(0)));
  std::vector<std::optional<Decimal>> out(v.size());
  for (auto _ : state) {
    for (size_t i = 0; i < v.size(); ++i) out[i] = parse_decimal(v[i]);
    benchmark::DoNotOptimize(out.data());
  }
  per_value(state, v.size());
}

void BM_parse_decimal_and_centre(benchmark::State& state) {
  const auto& v = values(static_cast<int>(state.range(0)));
  std::vector<std::optional<Decimal>> out(v.size());
  for (auto _ : state) {
    for (size_t i = 0; i < v.size(); ++i) out[i] = parse_decimal(v[i]);
    CentredColumn c = centre_exactly(out);
    benchmark::DoNotOptimize(c.values.data());
  }
  per_value(state, v.size());
}

// Arg 0: "45.2371"-style values; arg 1: "1000000000000.4"-style values.
BENCHMARK(BM_from_chars_double)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_parse_decimal)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_parse_decimal_and_centre)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
