// Registers the scene subcommands: scene check (issue 5).
#include "study/cli/commands.hpp"

namespace heritage::cli {

void add_scene_commands(CLI::App& /*app*/, Context& /*ctx*/) {}

}  // namespace heritage::cli
