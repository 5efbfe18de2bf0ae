#include "study/power/power_sim.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/output_file.hpp"
#include "study/dataset/study_analysis.hpp"
#include "study/dataset/study_dataset.hpp"
#include "study/enrollment/random_stream.hpp"
#include "study/participants/simulate.hpp"
#include "study/power/normal_model.hpp"
#include "study/power/planned_effects.hpp"
#include "study/power/vary.hpp"
#include "study/protocol/loader.hpp"
#include "study/store/sha256_stream.hpp"
#include "study/store/study_store.hpp"

namespace heritage::study::power {

namespace {

using common::Result;
using common::Status;

// Where scratch databases go: $TMPDIR, else /dev/shm (memory), else the system's temporary folder.
std::filesystem::path scratch_folder() {
  if (const char* t = std::getenv("TMPDIR"); t && *t) return t;
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0) return "/dev/shm";
  return std::filesystem::temp_directory_path(ec);
}

// A scratch database's path, removed with its -wal and -shm files when this goes.
class ScratchDatabase {
 public:
  ScratchDatabase() {
    static std::atomic<std::uint64_t> counter{0};
    path_ = scratch_folder() /
            ("heritage-power-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + ".db");
    remove();
  }
  ~ScratchDatabase() { remove(); }
  ScratchDatabase(const ScratchDatabase&) = delete;
  ScratchDatabase& operator=(const ScratchDatabase&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  void remove() {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(path_.string() + suffix, ec);
  }
  std::filesystem::path path_;
};

struct Simulated {
  StudyAnalysis analysis;
  std::uint64_t ticks = 0;
  double simulated_s = 0;
};

// `heritage simulate` then `heritage analyze`, on a scratch database.
Result<Simulated> simulate_and_analyse(const ReplicateSpec& spec) {
  auto protocol = parse_protocol(spec.protocol_text, spec.file, spec.base_dir);
  HERITAGE_TRY(protocol);
  protocol->source_path = spec.file;
  ScratchDatabase db;
  participants::SimulateOptions o;
  o.protocol_path = spec.file;
  o.protocol = &*protocol;
  o.db_path = db.path();
  o.participants = spec.participants;
  o.seed = spec.stream_seed;
  o.jobs = 1;
  o.record_telemetry = spec.keep_telemetry;
  o.scratch_database = true;
  o.skip_visual_only_effects = spec.skip_visual_only_effects;
  common::Log quiet([](const common::LogRecord&) {});
  auto report = participants::simulate_study(o, quiet);
  HERITAGE_TRY(report);
  // Read back as `analyze` reads a study, less the integrity check: the
  // scratch file was written a moment ago by this process and is deleted after.
  auto opened = store::open_study(db.path(), /*read_only=*/true, /*scratch=*/true);
  HERITAGE_TRY(opened);
  auto data = load_study_data(*opened, db.path().string());
  HERITAGE_TRY(data);
  auto analysis = analyse_study(*data, analysis::SsType::type3);
  HERITAGE_TRY(analysis);
  return Simulated{std::move(*analysis), report->ticks, report->simulated_s};
}

// A simulated replicate's outcome for each planned effect.
ReplicateOutcome outcome_of(const Simulated& sim, const std::vector<PlannedEffect>& effects) {
  ReplicateOutcome out;
  for (const auto& e : effects) out.effects.push_back(effect_outcome(sim.analysis, e));
  out.ticks = sim.ticks;
  out.simulated_s = sim.simulated_s;
  return out;
}

std::string sha256_hex(const std::string& text) {
  store::Sha256Stream s;
  s.update(text);
  return s.hex_final();
}

std::string seconds_text(double s) {
  char buf[64];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

// Everything a run needs before its first replicate.
struct Plan {
  RunIdentity identity;
  std::vector<std::string> texts;  // the varied protocol per vary value (one when nothing varies), target_n unset
  nlohmann::json document;
  std::optional<AnalysisPlan> analysis_plan;  // the protocol's sealed plan: it names the effects
  std::string file;
  std::filesystem::path base_dir;
  struct Cell {
    int participants = 0;
    std::optional<double> vary_value;
    size_t text = 0;
  };
  std::vector<Cell> cells;
};

Status check_options(const PowerSimOptions& o) {
  if (o.participants.empty()) return common::bad_input("--participants", "", "give at least one sample size");
  for (int n : o.participants)
    if (n < 2 || n > 100000) return common::bad_input("--participants", std::to_string(n), "must be in [2, 100000]");
  for (size_t i = 1; i < o.participants.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (o.participants[i] == o.participants[j])
        return common::bad_input("--participants", std::to_string(o.participants[i]), "is given twice");
  if (o.replicates < 1 || o.replicates > 1000000) return common::bad_input("--replicates", "", "must be in [1, 1000000]");
  if (o.jobs < 1 || o.jobs > 256) return common::bad_input("--jobs", "", "must be in [1, 256]");
  if (o.shard_count < 1 || o.shard_count > 100000 || o.shard_index < 0 || o.shard_index >= o.shard_count)
    return common::bad_input("--shard", "", "must be i/n with 0 <= i < n <= 100000");
  if (!(o.alpha > 0 && o.alpha < 1)) return common::bad_input("--alpha", "", "must be in (0, 1)");
  if (o.checkpoint_every < 1) return common::bad_input("--checkpoint-every", "", "must be >= 1");
  if (o.ranks < 1 || o.rank < 0 || o.rank >= o.ranks) return common::bad_input("mpi", "rank", "must be in [0, ranks)");
  if (o.vary) {
    if (o.vary->values.empty()) return common::bad_input("--vary", o.vary->name, "give at least one value");
    for (double v : o.vary->values)
      if (!std::isfinite(v)) return common::bad_input("--vary", o.vary->name, "values must be finite numbers");
  }
  return {};
}

Result<Plan> make_plan(const PowerSimOptions& o) {
  HERITAGE_TRY(check_options(o));
  Plan plan;
  plan.file = o.protocol_path.string();
  std::ifstream in(o.protocol_path, std::ios::binary);
  if (!in) return common::bad_input(plan.file, "", "cannot open the protocol");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  auto protocol = parse_protocol(text, plan.file, o.protocol_path.parent_path());
  HERITAGE_TRY(protocol);
  plan.base_dir = o.protocol_path.parent_path();
  plan.document = nlohmann::json::parse(text);  // parse_protocol has accepted it
  plan.analysis_plan = protocol->analysis_plan;
  RunIdentity& id = plan.identity;
  id.protocol_id = protocol->id;
  id.protocol_sha256 = sha256_hex(text);
  id.participants = o.participants;
  id.replicates = o.replicates;
  id.seed = o.seed;
  id.vary = o.vary;
  id.alpha = o.alpha;
  if (o.validate) {
    if (o.vary) return common::bad_input("--vary", o.vary->name, "cannot be used with --validate-normal");
    id.mode = "validate-normal";
    id.validate = to_json(*o.validate);
    id.fast_path = {{"participants", "normal model (no sessions, no database)"}};
    for (int n : o.participants)
      if (n < 2 * cells(*o.validate) || n % cells(*o.validate) != 0)
        return common::bad_input("--participants", std::to_string(n),
                                 "must be a multiple of the normal model's " + std::to_string(cells(*o.validate)) +
                                     " cells with at least 2 per cell");
    id.effects = normal_model_effects(*o.validate);
    id.effects_from = "the normal model's factorial effects";
  } else {
    id.mode = "mechanistic";
    id.fast_path = {{"database", "scratch SQLite file per replicate (synchronous=OFF), read back without an integrity check, deleted after its analysis"},
                    {"telemetry", o.keep_telemetry ? "sampled and stored" : "not sampled, not stored"},
                    {"visual_only_effects", "fabric_deformation left out (only the renderer reads it)"},
                    {"path", "simulate_study + load_study_data + analyse_study (as heritage simulate, analyze)"}};
  }
  if (o.vary) {
    HERITAGE_TRY(check_vary_name(plan.document, o.vary->name));
    for (double v : o.vary->values) {
      nlohmann::json doc = with_value(plan.document, o.vary->name, v);
      const std::string varied = doc.dump(2);
      auto p = parse_protocol(varied, plan.file, plan.base_dir);
      if (!p) {
        common::Error e = p.error();
        char value[64];
        std::snprintf(value, sizeof value, "%g", v);
        return common::bad_input("--vary", o.vary->name + "=" + value, e.message());
      }
      plan.texts.push_back(varied);
    }
  } else {
    plan.texts.push_back(text);
  }
  for (size_t t = 0; t < plan.texts.size(); ++t)
    for (int n : o.participants)
      plan.cells.push_back(Plan::Cell{n, o.vary ? std::optional<double>(o.vary->values[t]) : std::nullopt, t});
  return plan;
}

// The protocol text of a cell: its varied document. A study of N below the
// protocol's target enrols the first N of its allocation table (blocks and
// the override sub-arms spread through it in proportion); above it, the
// table is made for N.
ReplicateSpec replicate_spec(const Plan& plan, const Plan::Cell& cell, std::uint64_t stream_seed, bool keep_telemetry) {
  nlohmann::json doc = nlohmann::json::parse(plan.texts[cell.text]);
  const int target = doc["design"].value("target_n", 0);
  if (cell.participants > target) doc["design"]["target_n"] = cell.participants;
  return ReplicateSpec{doc.dump(2), plan.file, plan.base_dir, cell.participants, stream_seed, keep_telemetry, true};
}

}  // namespace

std::uint64_t replicate_seed(std::uint64_t seed, int participants, std::optional<double> vary_value, int replicate) {
  char value[64] = "none";
  if (vary_value) std::snprintf(value, sizeof value, "%.17g", *vary_value);
  return RandomStream::mix(seed, "power-sim/N=" + std::to_string(participants) + "/vary=" + value +
                                     "/replicate=" + std::to_string(replicate));
}

Result<ReplicateOutcome> run_replicate(const ReplicateSpec& spec, const std::vector<PlannedEffect>& effects) {
  auto sim = simulate_and_analyse(spec);
  HERITAGE_TRY(sim);
  return outcome_of(*sim, effects);
}

Status write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  return common::write_output_file(path, text, /*replace=*/true);
}

void absorb(PowerSimResult& into, const PowerSimResult& part) {
  for (size_t k = 0; k < part.outcomes.size() && k < into.outcomes.size(); ++k)
    if (part.outcomes[k] && !into.outcomes[k]) into.outcomes[k] = part.outcomes[k];
}

Result<PowerSimResult> run_power_sim(const PowerSimOptions& options, common::Log& log, const Progress& progress) {
  auto plan = make_plan(options);
  HERITAGE_TRY(plan);
  const int R = options.replicates;
  const size_t tasks = plan->cells.size() * static_cast<size_t>(R);
  auto seed_of = [&](size_t k) {
    const auto& cell = plan->cells[k / static_cast<size_t>(R)];
    return replicate_seed(options.seed, cell.participants, cell.vary_value, static_cast<int>(k % static_cast<size_t>(R)));
  };
  auto spec_of = [&](size_t k) {
    return replicate_spec(*plan, plan->cells[k / static_cast<size_t>(R)], seed_of(k), options.keep_telemetry);
  };

  // The pilot: replicate 0 of the largest N (of the first varied value). In a
  // mechanistic run its analysis fixes the planned effects; it is also the
  // replicate whose time is extrapolated.
  size_t pilot = 0;
  for (size_t c = 0; c < options.participants.size(); ++c)
    if (plan->cells[c].participants > plan->cells[pilot / static_cast<size_t>(R)].participants) pilot = c * static_cast<size_t>(R);
  const int pilot_n = plan->cells[pilot / static_cast<size_t>(R)].participants;
  // Under MPI with a broadcast only rank 0 runs the pilot; the planned
  // effects it fixes are sent to the other ranks.
  const bool shared_pilot = options.broadcast && options.ranks > 1;
  const bool runs_pilot = !shared_pilot || options.rank == 0;
  const bool sends_effects = shared_pilot && !options.validate;

  // This process's tasks: those of its shard, dealt round the ranks from the
  // pilot's position, so that the rank that runs the pilot owns it.
  const auto shards = static_cast<size_t>(options.shard_count), ranks = static_cast<size_t>(options.ranks);
  const size_t pilot_turn = pilot % shards == static_cast<size_t>(options.shard_index) ? (pilot / shards) % ranks : 0;
  std::vector<size_t> mine;
  size_t position = 0;
  for (size_t k = static_cast<size_t>(options.shard_index); k < tasks; k += shards)
    if ((position++ + ranks - pilot_turn) % ranks == static_cast<size_t>(options.rank)) mine.push_back(k);

  // The checkpoint, read before the pilot (it is checked against the run's
  // identity once the effects are known). Under a shared pilot a rank whose
  // checkpoint is bad still takes part in the broadcast, then fails.
  std::optional<PowerSimResult> saved;
  Status saved_status;
  if (!options.checkpoint_path.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(options.checkpoint_path, ec)) {
      const std::string file = options.checkpoint_path.string();
      std::ifstream in(options.checkpoint_path, std::ios::binary);
      const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
      if (j.is_discarded()) {
        saved_status = common::bad_input(file, "", "checkpoint is not valid JSON (delete it to start over)");
      } else if (auto read = shard_from_json(j, file); read) {
        saved = std::move(*read);
      } else {
        saved_status = read.error();
      }
    }
  }
  if (!sends_effects) HERITAGE_TRY(saved_status);
  auto first_pending = [&]() -> std::optional<size_t> {
    for (size_t k : mine)
      if (k != pilot && !(saved && k < saved->outcomes.size() && saved->outcomes[k])) return k;
    return std::nullopt;
  };

  const auto pilot_start = std::chrono::steady_clock::now();
  std::optional<ReplicateOutcome> pilot_outcome;
  Status pilot_status = saved_status;  // under a shared pilot, an error here goes to the other ranks
  if (pilot_status && runs_pilot && options.validate) {
    auto o = run_normal_replicate(*options.validate, pilot_n, seed_of(pilot), plan->identity.effects);
    HERITAGE_TRY(o);
    pilot_outcome = std::move(*o);
  } else if (pilot_status && runs_pilot) {
    auto sim = simulate_and_analyse(spec_of(pilot));
    if (sim) {
      auto selection = planned_effects(plan->analysis_plan, sim->analysis);
      plan->identity.effects = std::move(selection.effects);
      plan->identity.effects_from = std::move(selection.source);
      plan->identity.not_simulated = std::move(selection.not_simulated);
      if (plan->identity.effects.empty())
        pilot_status = common::bad_input("--participants", std::to_string(pilot_n),
                                         "the pilot replicate at this N has no analysable effect; use a larger N");
      else
        pilot_outcome = outcome_of(*sim, plan->identity.effects);
    } else {
      pilot_status = sim.error();
    }
  }
  const double pilot_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - pilot_start).count();

  // Under a shared pilot the other ranks run their first replicate meanwhile,
  // then take the effects from rank 0.
  std::optional<std::pair<size_t, Result<Simulated>>> early;
  if (sends_effects) {
    if (options.rank == 0) {
      options.broadcast(pilot_status ? to_json(plan->identity).dump() : "error:" + pilot_status.error().message());
    } else {
      if (const auto k = first_pending(); k && saved_status) early.emplace(*k, simulate_and_analyse(spec_of(*k)));
      const std::string text = options.broadcast("");
      if (text.rfind("error:", 0) == 0) return common::failure("mpi", "rank 0", text.substr(6));
      auto id = identity_from_json(nlohmann::json::parse(text), "mpi rank 0");
      HERITAGE_TRY(id);
      // Everything but the effects is this rank's own: it must agree.
      RunIdentity agreed = plan->identity;
      agreed.effects = id->effects;
      agreed.effects_from = id->effects_from;
      agreed.not_simulated = id->not_simulated;
      if (to_json(agreed) != to_json(*id))
        return common::failure("mpi", "rank " + std::to_string(options.rank), "rank 0 has a different run identity");
      plan->identity = std::move(agreed);
    }
  }
  HERITAGE_TRY(pilot_status);

  PowerSimResult result;
  result.identity = plan->identity;
  result.shard_index = options.shard_index;
  result.shard_count = options.shard_count;
  result.outcomes.resize(tasks);

  // Resume from the checkpoint: it must be of this run and shard.
  if (saved) {
    const std::string file = options.checkpoint_path.string();
    if (to_json(saved->identity) != to_json(result.identity) || saved->shard_index != result.shard_index ||
        saved->shard_count != result.shard_count)
      return common::bad_input(file, "", "checkpoint is of a different run or shard (delete it to start over)");
    absorb(result, *saved);
  }
  int resumed = 0;
  for (size_t k : mine) resumed += result.outcomes[k] ? 1 : 0;
  if (early) {
    HERITAGE_TRY(early->second);
    if (!result.outcomes[early->first]) result.outcomes[early->first] = outcome_of(*early->second, result.identity.effects);
  }
  std::vector<size_t> pending;
  for (size_t k : mine)
    if (!result.outcomes[k]) {
      if (k == pilot && pilot_outcome) result.outcomes[k] = pilot_outcome;
      else pending.push_back(k);
    }
  const int total = static_cast<int>(mine.size());
  std::atomic<int> done{total - static_cast<int>(pending.size())};

  if (options.announce && runs_pilot) {
    const double per_participant_s = pilot_s / pilot_n;
    double cost_s = 0;
    for (size_t k : pending) cost_s += per_participant_s * plan->cells[k / static_cast<size_t>(R)].participants;
    const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(pending.size())));
    char line[512];
    std::snprintf(line, sizeof line,
                  "%zu replicates to run here (%d resumed from the checkpoint), estimated %s with %d job(s): one "
                  "replicate of N = %d took %.2f s",
                  pending.size(), resumed, seconds_text(cost_s / jobs).c_str(), jobs, pilot_n, pilot_s);
    options.announce(line);
  }

  std::mutex mutex;              // guards result.outcomes and the checkpoint
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::optional<common::Error> error;
  int since_checkpoint = 0;
  auto checkpoint = [&]() -> Status {  // with `mutex` held
    since_checkpoint = 0;
    if (options.checkpoint_path.empty()) return {};
    return write_file_atomically(options.checkpoint_path, shard_to_json(result).dump());
  };
  auto worker = [&] {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= pending.size() || failed.load()) return;
      const size_t k = pending[i];
      Result<ReplicateOutcome> o =
          options.validate ? run_normal_replicate(*options.validate, plan->cells[k / static_cast<size_t>(R)].participants,
                                                  seed_of(k), plan->identity.effects)
                           : run_replicate(spec_of(k), plan->identity.effects);
      std::lock_guard<std::mutex> lock(mutex);
      if (!o) {
        if (!error) error = o.error();
        failed = true;
        return;
      }
      result.outcomes[k] = std::move(*o);
      if (++since_checkpoint >= options.checkpoint_every) {
        if (auto s = checkpoint(); !s) {
          if (!error) error = s.error();
          failed = true;
          return;
        }
      }
      const int d = ++done;
      if (progress) progress(d, total);
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(pending.size())));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!error && !pending.empty()) {
      if (auto s = checkpoint(); !s) error = s.error();
    }
  }
  if (error) return *error;
  log.info("power-sim: " + std::to_string(total) + " replicates on this process");
  return result;
}

}  // namespace heritage::study::power
