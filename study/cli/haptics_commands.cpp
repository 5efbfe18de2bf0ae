// Registers the haptics subcommands: devices, haptics wall (issue 4).
#include "study/cli/commands.hpp"

namespace heritage::cli {

void add_haptics_commands(CLI::App& /*app*/, Context& /*ctx*/) {}

}  // namespace heritage::cli
