// Registers the study subcommands: study init|enroll|status|withdraw|verify|export.
#include <nlohmann/json.hpp>

#include <iostream>

#include "common/clock.hpp"
#include "study/cli/commands.hpp"
#include "study/protocol/loader.hpp"
#include "study/store/study_store.hpp"

namespace heritage::cli {

namespace {

struct InitArgs {
  std::string protocol;
  std::string db;
};

int run_init(const InitArgs& args, Context& ctx) {
  auto protocol = study::load_protocol(args.protocol);
  if (!protocol.ok()) return ctx.fail(protocol.error());
  study::store::CreateOptions options;
  options.at_utc = common::system_utc_now();
  if (auto s = study::store::create_study(args.db, *protocol, options); !s.ok()) return ctx.fail(s.error());
  const auto& wall = protocol->haptics.wall_check;
  ctx.out << "created study '" << protocol->id << "' in " << args.db << " (target N = " << protocol->target_n << ")\n";
  if (!wall.ok())
    ctx.out << "note: " << wall.explanation << "; the protocol "
            << (protocol->haptics.passivity_control ? "enables passivity control" : "overrides the device limit")
            << ", so it runs\n";
  return 0;
}

}  // namespace

void add_study_commands(CLI::App& app, Context& ctx) {
  auto* study = app.add_subcommand("study", "Create and manage a study database");
  study->require_subcommand(1);

  auto init_args = std::make_shared<InitArgs>();
  auto* init = study->add_subcommand("init", "Create a study database from a validated protocol");
  init->add_option("--protocol", init_args->protocol, "Protocol JSON file")->required();
  init->add_option("--db", init_args->db, "Database file to create (must not exist)")->required();
  init->callback([init_args, &ctx] { run_init(*init_args, ctx); });
}

}  // namespace heritage::cli
