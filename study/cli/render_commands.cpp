// Registers the render subcommands: render (issue 6).
#include "study/cli/commands.hpp"

namespace heritage::cli {

void add_render_commands(CLI::App& /*app*/, Context& /*ctx*/) {}

}  // namespace heritage::cli
