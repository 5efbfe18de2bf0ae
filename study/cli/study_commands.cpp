// Registers the study subcommands: study init|enroll|status|withdraw|verify|export.
#include "study/cli/commands.hpp"

namespace heritage::cli {

void add_study_commands(CLI::App& /*app*/, Context& /*ctx*/) {}

}  // namespace heritage::cli
