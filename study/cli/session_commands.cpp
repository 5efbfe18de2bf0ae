// Registers `heritage session run --db FILE --participant CODE`: the
// interactive session app (study/app/session_app.hpp). Built only when the
// app library exists (HERITAGE_HAVE_APP).
#ifdef HERITAGE_HAVE_APP

#include <cstdlib>
#include <memory>
#include <ostream>
#include <string>

#include "study/app/session_app.hpp"
#include "study/cli/commands.hpp"

namespace heritage::cli {

namespace {

struct SessionRunArgs {
  std::string db;
  std::string participant;
  std::string size = "1280x720";
  bool no_console = false;
  bool no_render = false;
  std::string libhd;
  std::string measure;
  double measure_seconds = 0;
  std::string screenshots;
};

int run_session(const SessionRunArgs& args, Context& ctx) {
  study::app::SessionAppOptions o;
  o.db_path = args.db;
  o.participant_code = args.participant;
  const auto x = args.size.find('x');
  char* end = nullptr;
  const long w = x == std::string::npos ? 0 : std::strtol(args.size.c_str(), &end, 10);
  const long h = x == std::string::npos ? 0 : std::strtol(args.size.c_str() + x + 1, &end, 10);
  if (x == std::string::npos || end == nullptr || *end != '\0')
    return ctx.fail(common::bad_input("--size", "", "must be WIDTHxHEIGHT in pixels, e.g. 1280x720"));
  o.width_px = static_cast<int>(w);
  o.height_px = static_cast<int>(h);
  o.console = !args.no_console;
  o.render = !args.no_render;
  o.libhd = args.libhd;
  if (o.libhd.empty())
    if (const char* env = std::getenv("HERITAGE_LIBHD")) o.libhd = env;
  if (o.libhd.empty()) o.libhd = "libHD.so";
  if (!args.measure.empty()) o.measure_path = args.measure;
  o.measure_seconds = args.measure_seconds;
  if (!args.screenshots.empty()) o.screenshot_dir = args.screenshots;
  auto report = study::app::run_session_app(o, ctx.log, ctx.out);
  if (!report.ok()) return ctx.fail(report.error());
  ctx.out << "session of " << args.participant << ": " << report->final_state << " (" << report->trials_committed
          << " trials committed now, " << report->interrupted_trials << " interrupted trials found)";
  if (report->window_closed) ctx.out << "; the window was closed: run the same command to resume";
  ctx.out << "\n";
  return 0;
}

}  // namespace

void add_session_commands(CLI::App& app, Context& ctx) {
  auto* session = app.add_subcommand("session", "Interactive sessions");
  session->require_subcommand(1);
  auto args = std::make_shared<SessionRunArgs>();
  auto* run = session->add_subcommand(
      "run", "Run (or resume) a participant's session: participant window + experimenter console");
  run->add_option("--db", args->db, "Study database")->required();
  run->add_option("--participant", args->participant, "Participant code (from `heritage study enroll`)")->required();
  run->add_option("--size", args->size, "Participant window size WIDTHxHEIGHT (default 1280x720)");
  run->add_flag("--no-console", args->no_console, "Do not open the experimenter console window");
  run->add_flag("--no-render", args->no_render, "Do not draw the scene (timing baseline for --measure)");
  run->add_option("--libhd", args->libhd, "OpenHaptics runtime library (default $HERITAGE_LIBHD or libHD.so)");
  run->add_option("--measure", args->measure, "Write frame time, snapshot-to-display latency and servo timing (JSON)");
  run->add_option("--measure-seconds", args->measure_seconds,
                  "Close the window after this many seconds of the first trial (leaves it running; scratch studies only)");
  run->add_option("--screenshots", args->screenshots, "Write PNG screenshots of each task and the console to this folder");
  run->callback([args, &ctx] { run_session(*args, ctx); });
}

}  // namespace heritage::cli

#endif  // HERITAGE_HAVE_APP
