// Registers the analysis subcommands: anova, analyze, power, check-summary (issue 3).
#include "study/cli/commands.hpp"

namespace heritage::cli {

void add_analysis_commands(CLI::App& /*app*/, Context& /*ctx*/) {}

}  // namespace heritage::cli
