// heritage: the command-line front end. Subcommands are registered by module;
// see commands.hpp. Parse errors are bad input (exit 2).
#include <iostream>

#include "study/cli/commands.hpp"

namespace heritage::cli {

int Context::fail(const common::Error& error) {
  err << "heritage: " << error.message() << '\n';
  exit_code = error.exit_code();
  return exit_code;
}

}  // namespace heritage::cli

int main(int argc, char** argv) {
  using namespace heritage;
  common::Log log = common::Log::to_stderr();
  cli::Context ctx{std::cout, std::cerr, log};

  CLI::App app{"Heritage: experiment runner and study manager for a multi-modal craft-heritage simulator"};
  app.name("heritage");
  app.require_subcommand(1);
  cli::add_study_commands(app, ctx);
  cli::add_analysis_commands(app, ctx);
  cli::add_model_commands(app, ctx);
  cli::add_art_commands(app, ctx);
  cli::add_haptics_commands(app, ctx);
  cli::add_scene_commands(app, ctx);
  cli::add_render_commands(app, ctx);
  cli::add_simulate_commands(app, ctx);
  cli::add_bench_commands(app, ctx);
#ifdef HERITAGE_HAVE_ANALYSIS
  cli::add_plot_commands(app, ctx);
  cli::add_power_sim_commands(app, ctx);
#endif
#ifdef HERITAGE_HAVE_APP
  cli::add_session_commands(app, ctx);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return ctx.exit_code;
}
