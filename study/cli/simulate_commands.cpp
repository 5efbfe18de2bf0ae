// Registers `heritage simulate`: a whole study run headless by simulated
// participants (study/participants/simulate.hpp). A progress bar goes to a
// terminal; piped output stays quiet.
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "study/cli/commands.hpp"
#include "study/participants/simulate.hpp"

namespace heritage::cli {

namespace {

struct SimulateArgs {
  std::string protocol;
  std::string db;
  int participants = 0;
  long long seed = -1;
  int jobs = 1;
};

int run_simulate(const SimulateArgs& args, Context& ctx) {
  study::participants::SimulateOptions options;
  options.protocol_path = args.protocol;
  options.db_path = args.db;
  if (args.participants != 0) options.participants = args.participants;
  if (args.seed >= 0) options.seed = static_cast<std::uint64_t>(args.seed);
  options.jobs = args.jobs;
  if (::isatty(STDERR_FILENO)) {
    options.progress = [](int done, int total) {
      const int width = 40;
      const int filled = total > 0 ? done * width / total : width;
      std::fprintf(stderr, "\r[%.*s%*s] %d/%d participants", filled, "########################################",
                   width - filled, "", done, total);
      if (done == total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  }
  auto report = study::participants::simulate_study(options, ctx.log);
  if (!report.ok()) return ctx.fail(report.error());
  char line[512];
  std::snprintf(line, sizeof line,
                "%s %s: %d participants (%d enrolled now, %d sessions completed now, %d interrupted trials rerun); "
                "%.0f s simulated in %.1f s wall (%.0fx real time)\n",
                report->resumed ? "resumed" : "simulated", args.db.c_str(), report->total_participants,
                report->enrolled_now, report->completed_now, report->interrupted_trials, report->simulated_s,
                report->wall_s, report->wall_s > 0 ? report->simulated_s / report->wall_s : 0.0);
  ctx.out << line;
  return 0;
}

}  // namespace

void add_simulate_commands(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sim = app.add_subcommand("simulate", "Run a whole study with simulated participants (resumes an existing database)");
  sim->add_option("--protocol", args->protocol, "Protocol JSON file")->required();
  sim->add_option("--db", args->db, "Study database (created, or resumed when it exists)")->required();
  sim->add_option("--participants", args->participants, "Participants to enroll (default: the protocol's target N)")
      ->check(CLI::Range(1, 100000));
  sim->add_option("--seed", args->seed, "Seed of the participants' streams (default: the protocol's seed)")
      ->check(CLI::Range(0LL, 1LL << 53));
  sim->add_option("--jobs", args->jobs, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 256));
  sim->callback([args, &ctx] { run_simulate(*args, ctx); });
}

}  // namespace heritage::cli
