// The power-sim fidelity knobs (issue 19 item 6): how much simulator fidelity
// does the power conclusion need? Each run is `heritage power-sim` (the
// library's run_power_sim, fast path) on protocols/paper-replication.json at
// one sample size, R replicates, with one fidelity knob changed:
//   - contact_segments: ceramic_glazing.json's profile_samples;
//   - fabric_grid: silk_embroidery.json's grid_nodes (the fast path leaves
//     the fabric's displacement field out, so this knob should change
//     neither the cost nor the power: the bench shows that it does not);
//   - touch_substeps: the simulated Touch's integration steps per servo
//     period, the protocol's simulation.fidelity.touch_substeps;
//   - glaze_deposition_period: ceramic_glazing.json's deposition_period_s,
//     the setting in ms (1 ms: a deposit every servo step).
// At the seed's parameters the embroidery mode effect has a power of 1 at
// N = 48, where no knob can move it. Every run therefore weakens it with
// --vary simulation.population.depth_sd_mono_mm=V, the visual arm's depth
// noise, V from $HERITAGE_FIDELITY_MONO_SD_MM (default 0.47 mm: the stereo
// arm's, instead of the seed's 0.66 mm, so that only the haptic cues separate
// the arms); the power is then mid-range (about 0.7 at N = 48).
// Every setting runs the same replicate seeds (common random numbers), so the
// change against the reference setting (the finest in the sweep) is the
// knob's own, not Monte Carlo noise between independent runs. Reported for
// the embroidery mode effect (the planned effect "mean_error_mm: mode
// [embroidery]", the stitches' mean error):
//   error           |power(setting) - power(reference)|, the knob's label
//                   power_fidelity (series: the knob);
//   power, power_ci_low, power_ci_high
//                   the estimated power at the setting, Clopper-Pearson 95 %;
//   decision_flips  replicates whose significance (p < alpha) differs from
//                   the reference's same replicate;
//   mean_abs_dp     mean |p - p_reference| over the replicates.
// The time is the CPU time of one replicate (the run's process CPU time / R,
// run with --jobs 2): less sensitive than wall time to other processes.
// $HERITAGE_FIDELITY_N (default 48) and $HERITAGE_FIDELITY_R (default 30) set
// the size and the replicates, so the whole sweep runs in minutes.
#include <sys/resource.h>
#include <unistd.h>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "bench/knob.hpp"
#include "common/check.hpp"
#include "common/log.hpp"
#include "engine/haptics/simulated_touch.hpp"
#include "study/power/power_sim.hpp"

namespace heritage::bench {
namespace {

namespace fs = std::filesystem;
using study::power::PowerSimResult;

// A number from the environment, or `fallback` when unset or outside [lo, hi].
template <typename T>
T env_number(const char* name, T fallback, T lo, T hi) {
  const char* e = std::getenv(name);
  const double v = e ? std::atof(e) : static_cast<double>(fallback);
  return v >= lo && v <= hi ? static_cast<T>(v) : fallback;  // the range is checked before the conversion
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Sets every member named `key` (at any depth) to `value`.
void set_every(nlohmann::json& j, const std::string& key, const nlohmann::json& value) {
  if (j.is_object()) {
    for (auto& [k, v] : j.items()) {
      if (k == key) v = value;
      else set_every(v, key, value);
    }
  } else if (j.is_array()) {
    for (auto& v : j) set_every(v, key, value);
  }
}

struct Knob {
  const char* id;          // the series
  const char* scene;       // the scene file it lives in; null: the protocol's simulation.fidelity
  const char* key;         // its member there
  const char* unit;        // the setting's unit in the label
  double per_setting = 1;  // the member's value per unit of the setting (1: the setting, an integer)
};
const Knob kKnobs[] = {{"contact_segments", "ceramic_glazing.json", "profile_samples", "segments"},
                       {"fabric_grid", "silk_embroidery.json", "grid_nodes", "nodes per side"},
                       {"touch_substeps", nullptr, "touch_substeps", "substeps"},
                       {"glaze_deposition_period", "ceramic_glazing.json", "deposition_period_s", "ms", 1e-3}};

// A setting as the member's JSON value.
nlohmann::json member_value(const Knob& k, int setting) {
  if (k.per_setting == 1) return setting;
  return setting * k.per_setting;
}

// The first numeric member named `key` (at any depth); -1 when none.
double find_number(const nlohmann::json& j, const std::string& key) {
  if (j.is_object()) {
    for (const auto& [name, v] : j.items()) {
      if (name == key && v.is_number()) return v.get<double>();
      if (const double found = find_number(v, key); found >= 0) return found;
    }
  } else if (j.is_array()) {
    for (const auto& v : j)
      if (const double found = find_number(v, key); found >= 0) return found;
  }
  return -1;
}

// The shipped value of a knob: its member in the shipped scene, or the simulated Touch's default.
int shipped_value(const Knob& k) {
  if (!k.scene) return engine::haptics::SimulatedTouchParams{}.substeps;
  const double found = find_number(read_json(fs::path(HERITAGE_SOURCE_DIR) / "protocols/scenes" / k.scene), k.key);
  CHECK_GE(found, 0);
  return static_cast<int>(std::lround(found / k.per_setting));
}

// The replication protocol in a folder of its own, with copies of its scenes
// where `knob` is set to `value`; the protocol's path.
fs::path variant(const fs::path& dir, const Knob& knob, int value) {
  const fs::path src = fs::path(HERITAGE_SOURCE_DIR) / "protocols";
  fs::create_directories(dir / "scenes");
  nlohmann::json protocol = read_json(src / "paper-replication.json");
  for (auto& task : protocol["tasks"]) {
    const std::string name = fs::path(task["scene"].get<std::string>()).filename().string();
    nlohmann::json scene = read_json(src / "scenes" / name);
    scene.erase("$schema");
    if (knob.scene && name == knob.scene) set_every(scene, knob.key, member_value(knob, value));
    std::ofstream(dir / "scenes" / name) << scene.dump(2);
    task["scene"] = "scenes/" + name;
  }
  if (!knob.scene) protocol["simulation"]["fidelity"][knob.key] = value;
  std::ofstream(dir / "paper-replication.json") << protocol.dump(2);
  return dir / "paper-replication.json";
}

struct Measured {
  PowerSimResult result;
  double cpu_s_per_replicate = 0;
};

double process_cpu_s() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

Measured run(const Knob& knob, int value) {
  const fs::path dir = fs::temp_directory_path() /
                       ("heritage-bench-fidelity-" + std::to_string(::getpid()) + "-" + knob.id + "-" + std::to_string(value));
  fs::remove_all(dir);
  study::power::PowerSimOptions o;
  o.protocol_path = variant(dir, knob, value);
  o.participants = {env_number("HERITAGE_FIDELITY_N", 48, 2, 10000)};
  o.replicates = env_number("HERITAGE_FIDELITY_R", 30, 1, 100000);
  o.seed = 20261222;
  o.vary = study::power::VarySpec{"simulation.population.depth_sd_mono_mm",
                                  {env_number("HERITAGE_FIDELITY_MONO_SD_MM", 0.47, 0.0, 10.0)}};
  o.jobs = 2;
  common::Log quiet([](const common::LogRecord&) {});
  const double cpu0_s = process_cpu_s();
  auto r = study::power::run_power_sim(o, quiet);
  const double cpu_s = process_cpu_s() - cpu0_s;
  fs::remove_all(dir);
  if (!r.ok()) {
    std::fprintf(stderr, "power-sim: %s\n", r.error().message().c_str());
    std::exit(3);
  }
  return {std::move(r).value(), cpu_s / o.replicates};
}

// The index of the embroidery mode effect among the run's planned effects: the mean stitch error's.
constexpr const char* kEffect = "mean_error_mm: mode [embroidery]";
std::size_t embroidery_mode(const PowerSimResult& r) {
  const auto& effects = r.identity.effects;
  for (std::size_t i = 0; i < effects.size(); ++i)
    if (effects[i].id() == kEffect) return i;
  std::fprintf(stderr, "power-sim: the protocol plans no effect \"%s\"; it plans:\n", kEffect);
  for (const auto& e : effects) std::fprintf(stderr, "  %s\n", e.id().c_str());
  std::exit(3);
}

study::power::EffectPower power_of(const PowerSimResult& r, std::size_t e) {
  const auto cells = study::power::summarise(r);
  CHECK_EQ(cells.size(), 1u);
  return cells.front().effects.at(e);
}

void BM_PowerFidelity(benchmark::State& state) {
  const Knob& knob = kKnobs[state.range(0)];
  const int value = static_cast<int>(state.range(1)), reference = static_cast<int>(state.range(2));
  static std::map<std::pair<int, int>, Measured> cache;  // the reference runs once per knob
  auto measured = [&](int v) -> const Measured& {
    const auto key = std::make_pair(static_cast<int>(state.range(0)), v);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, run(knob, v)).first;
    return it->second;
  };
  const Measured& ref = measured(reference);
  const Measured& got = measured(value);
  for (auto _ : state) state.SetIterationTime(got.cpu_s_per_replicate);
  const std::size_t e = embroidery_mode(got.result);
  const double alpha = got.result.identity.alpha;
  int flips = 0;
  double sum_dp = 0;
  int n = 0;
  for (std::size_t k = 0; k < got.result.outcomes.size(); ++k) {
    const double p = got.result.outcomes[k]->effects.at(e).p, p_ref = ref.result.outcomes[k]->effects.at(e).p;
    flips += (p < alpha) != (p_ref < alpha);
    if (std::isfinite(p) && std::isfinite(p_ref)) {
      sum_dp += std::fabs(p - p_ref);
      ++n;
    }
  }
  const study::power::EffectPower power = power_of(got.result, e);
  const double power_ref = power_of(ref.result, e).power;
  state.counters["power"] = power.power;
  state.counters["power_ci_low"] = power.ci_low;
  state.counters["power_ci_high"] = power.ci_high;
  state.counters["power_reference"] = power_ref;
  state.counters["depth_sd_mono_mm"] = got.result.identity.vary->values.front();
  state.counters["decision_flips"] = flips;
  state.counters["mean_abs_dp"] = n ? sum_dp / n : NAN;
  state.counters["participants"] = got.result.identity.participants.front();
  state.counters["replicates"] = got.result.identity.replicates;
  report_knob(state,
              {.knob = "power_fidelity", .series = knob.id, .value = std::to_string(value) + " " + knob.unit,
               .is_default = value == shipped_value(knob), .error_unit = "power"},
              std::fabs(power.power - power_ref));
}
// Args: knob, setting, reference (the finest setting of the sweep).
BENCHMARK(BM_PowerFidelity)
    ->ArgNames({"knob", "setting", "reference"})
    ->Args({0, 32, 1024})->Args({0, 256, 1024})->Args({0, 1024, 1024})
    ->Args({1, 21, 33})->Args({1, 33, 33})
    ->Args({2, 2, 16})->Args({2, 4, 16})->Args({2, 8, 16})->Args({2, 16, 16})
    ->Args({3, 1, 1})->Args({3, 8, 1})->Args({3, 32, 1})
    ->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace heritage::bench
