// Registers the bench subcommands: bench.
#include "study/cli/commands.hpp"

namespace heritage::cli {

void add_bench_commands(CLI::App& /*app*/, Context& /*ctx*/) {}

}  // namespace heritage::cli
