// Registers `heritage power-sim` (study/power/power_sim.hpp): power by
// simulating the study many times, with --jobs threads, MPI ranks under
// mpirun, or one --shard i/n of a Slurm array; and `heritage power-sim merge`,
// which joins shard files into the run's result. Only rank 0 writes.
#ifdef HERITAGE_HAVE_ANALYSIS
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "study/cli/commands.hpp"
#include "study/power/mpi_ranks.hpp"
#include "study/power/normal_model.hpp"
#include "study/power/power_sim.hpp"

namespace heritage::cli {

namespace {

namespace power = study::power;

struct PowerSimArgs {
  std::string protocol;
  std::vector<int> participants;
  int replicates = 100;
  long long seed = 1;
  std::string out;
  std::string vary;
  int jobs = 1;
  std::string shard;
  std::string checkpoint;
  int checkpoint_every = 10;
  std::string validate;
  double alpha = 0.05;
  std::string svg;
  std::vector<std::string> plot_effects;
  bool keep_telemetry = false;
};

struct MergeArgs {
  std::vector<std::string> files;
  std::string out;
  std::string svg;
  std::vector<std::string> plot_effects;
};

common::Result<power::VarySpec> parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    return common::bad_input("--vary", text, "expected NAME=v1,v2,... (e.g. simulation.population.depth_sd_mono_mm=0.5,0.7)");
  power::VarySpec v;
  v.name = text.substr(0, eq);
  std::stringstream in(text.substr(eq + 1));
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') return common::bad_input("--vary", v.name, "'" + item + "' is not a number");
    v.values.push_back(x);
  }
  if (v.values.empty()) return common::bad_input("--vary", v.name, "give at least one value");
  return v;
}

common::Status parse_shard(const std::string& text, int& index, int& count) {
  if (text.empty()) return {};
  const auto slash = text.find('/');
  char* end_i = nullptr;
  char* end_n = nullptr;
  const std::string a = slash == std::string::npos ? "" : text.substr(0, slash);
  const std::string b = slash == std::string::npos ? "" : text.substr(slash + 1);
  const long i = std::strtol(a.c_str(), &end_i, 10);
  const long n = std::strtol(b.c_str(), &end_n, 10);
  if (a.empty() || b.empty() || *end_i != '\0' || *end_n != '\0' || n < 1 || n > 100000 || i < 0 || i >= n)
    return common::bad_input("--shard", text, "expected i/n with 0 <= i < n <= 100000 (i is 0-based, as SLURM_ARRAY_TASK_ID)");
  index = static_cast<int>(i);
  count = static_cast<int>(n);
  return {};
}

common::Status check_out_folder(const std::string& flag, const std::string& path) {
  if (path.empty()) return common::bad_input(flag, "", "is required");
  const std::filesystem::path p(path);
  const auto parent = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec))
    return common::bad_input(flag, path, "folder '" + parent.string() + "' does not exist");
  return {};
}

std::string svg_path_for(const std::string& out, const std::string& svg) {
  if (!svg.empty()) return svg;
  return std::filesystem::path(out).replace_extension(".svg").string();
}

// The effects the curve shows: those named, else all when there are few,
// else the main effect of the first measure's first factor in every measure.
std::vector<std::string> curve_effects(const power::PowerSimResult& r, const std::vector<std::string>& named) {
  if (!named.empty()) return named;
  std::vector<std::string> ids;
  if (r.identity.effects.size() <= 8) {
    for (const auto& e : r.identity.effects) ids.push_back(e.id());
    return ids;
  }
  const std::string first = r.identity.effects.front().effect;
  for (const auto& e : r.identity.effects)
    if (e.effect == first) ids.push_back(e.id());
  return ids;
}

// The run's result file and its power curve; nothing is written on an error.
int write_result(const power::PowerSimResult& r, const std::string& out, const std::string& svg,
                 const std::vector<std::string>& plot_effects, Context& ctx) {
  for (const auto& id : plot_effects) {
    bool known = false;
    for (const auto& e : r.identity.effects) known = known || e.id() == id;
    if (!known) return ctx.fail(common::bad_input("--plot-effect", id, "is not an effect of the run"));
  }
  std::ostringstream curve;
  if (auto s = power::write_power_svg(curve, r, curve_effects(r, plot_effects)); !s) return ctx.fail(s.error());
  const std::string svg_file = svg_path_for(out, svg);
  if (auto s = power::write_file_atomically(out, power::to_json(r).dump(2) + "\n"); !s) return ctx.fail(s.error());
  if (auto s = power::write_file_atomically(svg_file, curve.str()); !s) return ctx.fail(s.error());
  ctx.out << "wrote " << out << " and " << svg_file << ": " << r.identity.participants.size() << " sample size(s) x "
          << (r.identity.vary ? r.identity.vary->values.size() : 1) << " value(s) x " << r.identity.replicates
          << " replicates, " << r.identity.effects.size() << " planned effect(s)\n";
  return 0;
}

void progress_bar(int done, int total) {
  const int width = 40;
  const int filled = total > 0 ? done * width / total : width;
  std::fprintf(stderr, "\r[%.*s%*s] %d/%d replicates", filled, "########################################", width - filled,
               "", done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

int run_power_sim_on_rank(const PowerSimArgs& args, const power::MpiWorld& world, Context& ctx) {
  power::PowerSimOptions o;
  if (args.protocol.empty()) return ctx.fail(common::bad_input("--protocol", "", "is required"));
  if (auto s = check_out_folder("--out", args.out); !s) return ctx.fail(s.error());
  o.protocol_path = args.protocol;
  o.participants = args.participants;
  o.replicates = args.replicates;
  if (args.seed < 0) return ctx.fail(common::bad_input("--seed", "", "must be >= 0"));
  o.seed = static_cast<std::uint64_t>(args.seed);
  if (!args.vary.empty()) {
    auto v = parse_vary(args.vary);
    if (!v) return ctx.fail(v.error());
    o.vary = std::move(*v);
  }
  if (!args.validate.empty()) {
    auto m = power::parse_normal_model(args.validate);
    if (!m) return ctx.fail(m.error());
    o.validate = *m;
  }
  o.jobs = args.jobs;
  if (auto s = parse_shard(args.shard, o.shard_index, o.shard_count); !s) return ctx.fail(s.error());
  o.alpha = args.alpha;
  o.checkpoint_every = args.checkpoint_every;
  o.keep_telemetry = args.keep_telemetry;
  o.rank = world.rank;
  o.ranks = world.size;
  if (world.size > 1) o.broadcast = power::mpi_broadcast;
  const std::string checkpoint_base = args.checkpoint.empty() ? args.out + ".checkpoint" : args.checkpoint;
  auto rank_checkpoint = [&](int rank) {
    return world.size > 1 ? checkpoint_base + ".rank" + std::to_string(rank) + "of" + std::to_string(world.size)
                          : checkpoint_base;
  };
  const std::string checkpoint = rank_checkpoint(world.rank);
  o.checkpoint_path = checkpoint;
  power::Progress progress;
  if (world.rank == 0) {
    o.announce = [&ctx](const std::string& line) { ctx.err << "heritage power-sim: " << line << std::endl; };
    if (::isatty(STDERR_FILENO)) progress = progress_bar;
  }
  auto r = power::run_power_sim(o, ctx.log, progress);
  // Every rank sends its outcomes (or its error) to rank 0.
  const std::string mine = r ? power::shard_to_json(*r).dump() : "error:" + r.error().message();
  const std::vector<std::string> parts = power::mpi_gather(mine);
  if (world.rank != 0) return r ? 0 : ctx.fail(r.error());
  if (!r) return ctx.fail(r.error());
  power::PowerSimResult all = std::move(*r);
  for (size_t k = 1; k < parts.size(); ++k) {
    if (parts[k].rfind("error:", 0) == 0)
      return ctx.fail(common::failure("mpi", "rank " + std::to_string(k), parts[k].substr(6)));
    auto part = power::shard_from_json(nlohmann::json::parse(parts[k]), "mpi rank " + std::to_string(k));
    if (!part) return ctx.fail(part.error());
    power::absorb(all, *part);
  }
  if (!all.complete()) return ctx.fail(common::failure(args.out, "", "some replicates are missing after the gather"));
  int rc = 0;
  if (all.shard_count > 1) {
    if (auto s = power::write_file_atomically(args.out, power::shard_to_json(all).dump() + "\n"); !s) return ctx.fail(s.error());
    ctx.out << "wrote shard " << all.shard_index << "/" << all.shard_count << " to " << args.out
            << " (merge the shards with heritage power-sim merge)\n";
  } else {
    rc = write_result(all, args.out, args.svg, args.plot_effects, ctx);
  }
  if (rc == 0) {
    std::error_code ec;
    std::filesystem::remove(checkpoint, ec);
    for (int k = 1; k < world.size; ++k) std::filesystem::remove(rank_checkpoint(k), ec);
  }
  return rc;
}

int run_power_sim(const PowerSimArgs& args, Context& ctx) {
  const power::MpiWorld world = power::mpi_start();
  const int rc = run_power_sim_on_rank(args, world, ctx);
  const int agreed = power::mpi_agree_exit_code(rc);
  power::mpi_finish();
  ctx.exit_code = agreed;
  return agreed;
}

int run_merge(const MergeArgs& args, Context& ctx) {
  if (auto s = check_out_folder("--out", args.out); !s) return ctx.fail(s.error());
  std::vector<power::PowerSimResult> shards;
  for (const auto& f : args.files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) return ctx.fail(common::bad_input(f, "", "cannot open the shard file"));
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) return ctx.fail(common::bad_input(f, "", "is not valid JSON"));
    auto s = power::shard_from_json(j, f);
    if (!s) return ctx.fail(s.error());
    shards.push_back(std::move(*s));
  }
  auto merged = power::merge(shards, args.files);
  if (!merged) return ctx.fail(merged.error());
  return write_result(*merged, args.out, args.svg, args.plot_effects, ctx);
}

}  // namespace

void add_power_sim_commands(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<PowerSimArgs>();
  auto* ps = app.add_subcommand("power-sim", "Power by simulation: the study simulated and analysed many times per N");
  ps->add_option("--protocol", args->protocol, "Protocol JSON file");
  ps->add_option("--participants", args->participants, "Sample sizes, e.g. 24,48,72")->delimiter(',');
  ps->add_option("--replicates", args->replicates, "Simulated studies per sample size (and varied value)");
  ps->add_option("--seed", args->seed, "Seed of the replicates' streams");
  ps->add_option("--out", args->out, "Result JSON (a shard file with --shard); the SVG curve goes beside it");
  ps->add_option("--vary", args->vary, "NAME=v1,v2,...: a numeric protocol field by dotted path, e.g. "
                                       "simulation.population.depth_sd_mono_mm=0.5,0.66,0.8");
  ps->add_option("--jobs", args->jobs, "Worker threads (the result does not depend on it)");
  ps->add_option("--shard", args->shard, "i/n: run shard i (0-based) of n into --out, for a Slurm array");
  ps->add_option("--checkpoint", args->checkpoint, "Checkpoint file (default: OUT.checkpoint); a rerun resumes from it");
  ps->add_option("--checkpoint-every", args->checkpoint_every, "Replicates between checkpoints");
  ps->add_option("--validate-normal", args->validate,
                 "f=0.25,design=2x2: replace the participants by a normal model of effect size f (checks against "
                 "heritage power)");
  ps->add_option("--alpha", args->alpha, "Significance level");
  ps->add_option("--svg", args->svg, "Power curve SVG (default: OUT with .svg)");
  ps->add_option("--plot-effect", args->plot_effects, "Effect to plot, as in the JSON (\"tct_s: mode\"); repeatable");
  ps->add_flag("--keep-telemetry", args->keep_telemetry, "Sample and store telemetry in each replicate (slower)");

  auto margs = std::make_shared<MergeArgs>();
  auto* merge = ps->add_subcommand("merge", "Merge the shard files of one power-sim run");
  merge->add_option("files", margs->files, "Shard files")->required();
  merge->add_option("--out", margs->out, "Result JSON")->required();
  merge->add_option("--svg", margs->svg, "Power curve SVG (default: OUT with .svg)");
  merge->add_option("--plot-effect", margs->plot_effects, "Effect to plot; repeatable");
  merge->callback([margs, &ctx] { run_merge(*margs, ctx); });
  ps->callback([args, merge, &ctx] {
    if (merge->parsed()) return;
    run_power_sim(*args, ctx);
  });
}

}  // namespace heritage::cli

#endif  // HERITAGE_HAVE_ANALYSIS
