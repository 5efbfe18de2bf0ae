// The `heritage` CLI's shared context and the registration function of each
// module's subcommands. Every command reports a recoverable error as one line
// (file:field: reason) and exits 0 on success, 2 on bad input, 1 otherwise.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>

#include "common/log.hpp"
#include "common/result.hpp"

namespace heritage::cli {

struct Context {
  std::ostream& out;
  std::ostream& err;
  common::Log& log;
  int exit_code = 0;

  // Prints the error's one line to err, records its exit code, returns it.
  int fail(const common::Error& error);
};

void add_study_commands(CLI::App& app, Context& ctx);     // study init|enroll|status|...
void add_analysis_commands(CLI::App& app, Context& ctx);  // anova, analyze, power, check-summary
void add_art_commands(CLI::App& app, Context& ctx);       // art
void add_haptics_commands(CLI::App& app, Context& ctx);   // devices, haptics wall
void add_scene_commands(CLI::App& app, Context& ctx);     // scene check
void add_render_commands(CLI::App& app, Context& ctx);    // render
void add_bench_commands(CLI::App& app, Context& ctx);     // bench
void add_simulate_commands(CLI::App& app, Context& ctx);  // simulate
void add_model_commands(CLI::App& app, Context& ctx);     // model (mixed models, issue 16)
#ifdef HERITAGE_HAVE_ANALYSIS
void add_plot_commands(CLI::App& app, Context& ctx);      // plot trial
void add_power_sim_commands(CLI::App& app, Context& ctx); // power-sim, power-sim merge
#endif
#ifdef HERITAGE_HAVE_APP
void add_session_commands(CLI::App& app, Context& ctx);   // session run
#endif

}  // namespace heritage::cli
