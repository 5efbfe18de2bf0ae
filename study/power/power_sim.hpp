// Power by simulation (issue 19): many complete simulated studies per sample
// size, each analysed with the study's own analysis, and the share of them in
// which each planned effect comes out significant.
//
// A replicate is `heritage simulate` followed by `heritage analyze`, through
// the same code (participants::simulate_study, study::load_study_data,
// study::analyse_study), on the fast path: a temporary database with
// synchronous=OFF (store::OpenOptions::scratch), no telemetry and no fabric
// displacement field (only the renderer reads it). The
// validation mode replaces the mechanistic participants with a normal model of
// known effect size f, analysed by the same ANOVA, so its power can be checked
// against the noncentral F (analysis/power.hpp).
//
// Determinism: replicate r of size N at varied value v draws from the stream
// replicate_seed(seed, N, v, r). Every replicate's outcome is kept by its
// index in the run's task list, so the result does not depend on --jobs, the
// MPI rank count or the sharding: to_json(result) is byte-identical.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "common/log.hpp"
#include "common/result.hpp"

namespace heritage::study::power {

// A parameter of the protocol document, by dotted path, set to each value in
// turn (`--vary NAME=v1,v2,...`). A path that ends at an object with a "mean"
// (a population trait, simulation.population.<trait>) sets its mean; the
// field must be in the protocol file (study/power/vary.hpp). Examples:
// simulation.population.depth_sd_mono_mm,
// simulation.ablation.depth_noise_scale, physics.puncture.yield_force_N.
struct VarySpec {
  std::string name;
  std::vector<double> values;
};

// The validation mode's normal model: a between-subjects design with `levels`
// factors (e.g. {2, 2}), equal cells, unit error SD, and every effect (each
// main effect and interaction) of Cohen's f = `f`.
struct NormalModel {
  double f = 0.25;
  std::vector<int> levels{2, 2};
};

struct PowerSimOptions {
  std::filesystem::path protocol_path;      // required, also in validation mode (its seed and id are not used there)
  std::vector<int> participants;            // sample sizes, each >= 2
  int replicates = 100;
  std::uint64_t seed = 1;
  std::optional<VarySpec> vary;
  double alpha = 0.05;
  int jobs = 1;
  int shard_index = 0, shard_count = 1;     // --shard i/n (0-based i)
  std::filesystem::path checkpoint_path;    // empty: none; else resumed from and written atomically
  int checkpoint_every = 10;                // replicates between checkpoints
  std::optional<NormalModel> validate;      // --validate-normal
  bool keep_telemetry = false;              // fast path off for telemetry (a bench's comparison)
  // Distributed runs: this process is rank `rank` of `ranks` (MPI). The
  // shard's tasks are dealt round the ranks, starting with the pilot's on
  // rank 0.
  int rank = 0, ranks = 1;
  // Every rank calls it once with the same order of calls; it returns rank
  // 0's argument on every rank (MPI_Bcast, study/power/mpi_ranks.hpp). When
  // set, only rank 0 runs the pilot of a mechanistic run and broadcasts the
  // planned effects it fixed, while each other rank runs its first replicate;
  // when empty (ranks == 1, or a caller without MPI) every rank runs the
  // pilot itself.
  std::function<std::string(const std::string&)> broadcast;
  // Told, before the first replicate, what the run will cost (one timed
  // replicate, extrapolated). May be empty.
  std::function<void(const std::string&)> announce;
};

// One planned effect's test in one replicate.
struct EffectOutcome {
  double p = 1;               // NaN when the test was undefined in this replicate
  double effect_size = 0;     // partial eta squared (NaN when undefined)
};

struct ReplicateOutcome {
  std::vector<EffectOutcome> effects;  // by the run's planned-effect index
  std::uint64_t ticks = 0;             // servo ticks simulated (0 in validation mode)
  double simulated_s = 0;              // [s]
};

// An effect the run tests: "<dv>: <effect>" in a scope ("all" or a task id).
struct PlannedEffect {
  std::string dv, effect, scope;
  std::string id() const { return dv + ": " + effect + (scope == "all" ? "" : " [" + scope + "]"); }
};

struct EffectPower {
  std::string id;
  int replicates = 0;           // all replicates of the cell
  int undefined = 0;            // of them, with no p (not analysable, 0/0): counted as not significant
  int significant = 0;          // p < alpha
  double power = 0, ci_low = 0, ci_high = 0;  // significant / replicates, Clopper-Pearson 95 %
  double mean_effect_size = 0;  // mean partial eta squared over the defined replicates (NaN: none)
  std::vector<double> p_deciles;            // 10th..90th percentiles of p
  std::vector<int> p_histogram;             // 20 bins of width 0.05 on [0, 1]
  std::optional<double> analytic_power;     // validation mode: noncentral F
};

struct CellResult {
  int participants = 0;
  std::optional<double> vary_value;
  std::vector<EffectPower> effects;
  double simulated_s = 0;       // [s] simulated per replicate, mean
};

// The identity of a run: what a shard must share with the others to merge.
struct RunIdentity {
  std::string protocol_id;
  std::string protocol_sha256;
  std::string mode;             // "mechanistic" | "validate-normal"
  nlohmann::json validate;      // the normal model, null otherwise
  std::vector<int> participants;
  int replicates = 0;
  std::uint64_t seed = 0;
  std::optional<VarySpec> vary;
  double alpha = 0.05;
  std::vector<PlannedEffect> effects;
  std::string effects_from;     // "analysis_plan" (the protocol's sealed plan) or "every ANOVA effect"
  std::vector<std::string> not_simulated;  // plan hypotheses whose model a replicate does not fit
  nlohmann::json fast_path;     // how replicates were stored (recorded in the output)
};

// The per-task outcomes of a run or shard: task k = (cell c, replicate r)
// with k = c * replicates + r; cells in (vary value, N) order.
struct PowerSimResult {
  RunIdentity identity;
  int shard_index = 0, shard_count = 1;
  std::vector<std::optional<ReplicateOutcome>> outcomes;  // by task; empty in a shard's foreign tasks
  bool complete() const;                                  // every task of this shard present
};

// Called after each replicate on this process: (done, total for this process).
using Progress = std::function<void(int, int)>;

// Bad input (exit 2, nothing written) for every bad option, an unknown
// --vary name or a value the protocol rejects.
common::Result<PowerSimResult> run_power_sim(const PowerSimOptions& options, common::Log& log,
                                             const Progress& progress = {});

// One replicate: a whole simulated study of N participants of `protocol_text`
// (a protocol document, already varied) from `stream_seed`, analysed; the
// outcome of each of `effects`. `file` names the protocol in errors; scene
// paths resolve against `base_dir`.
struct ReplicateSpec {
  std::string protocol_text;
  std::string file;
  std::filesystem::path base_dir;
  int participants = 0;
  std::uint64_t stream_seed = 0;
  bool keep_telemetry = false;
  bool skip_visual_only_effects = true;  // the fabric's displacement field (participants::SimulateOptions)
};
common::Result<ReplicateOutcome> run_replicate(const ReplicateSpec& spec, const std::vector<PlannedEffect>& effects);

// The stream seed of replicate r of size N at a varied value (nullopt: none).
std::uint64_t replicate_seed(std::uint64_t seed, int participants, std::optional<double> vary_value, int replicate);

// The summaries per cell of a complete run (every task present).
std::vector<CellResult> summarise(const PowerSimResult& result);

nlohmann::json to_json(const RunIdentity& identity);
common::Result<RunIdentity> identity_from_json(const nlohmann::json& j, const std::string& file);
// A complete run: identity and the cells' summaries (no per-replicate data,
// no timings): byte-identical whatever the parallelism.
nlohmann::json to_json(const PowerSimResult& result);
// A shard or checkpoint: identity, shard and every present task's outcome.
nlohmann::json shard_to_json(const PowerSimResult& result);
common::Result<PowerSimResult> shard_from_json(const nlohmann::json& j, const std::string& file);

// Merges shards of one run into the complete run. Bad input when they are of
// different runs, overlap, are incomplete or do not cover every shard.
common::Result<PowerSimResult> merge(const std::vector<PowerSimResult>& shards, const std::vector<std::string>& files);

// The power curve: power against N, one series per effect in `effect_ids`
// (all when empty) and varied value, with CI whiskers as dashed lines.
common::Status write_power_svg(std::ostream& os, const PowerSimResult& result, const std::vector<std::string>& effect_ids);

// Writes `text` to a temporary file beside `path` and renames it into place:
// a reader (or a resumed run) sees the old file or the new one, never a part.
common::Status write_file_atomically(const std::filesystem::path& path, const std::string& text);

// Combines the outcomes of the ranks of one run (same identity and shard)
// into `into`: the gather step of an MPI run.
void absorb(PowerSimResult& into, const PowerSimResult& part);

}  // namespace heritage::study::power
