// Registers `heritage plot trial`: the SVG plots of one trial's stored
// telemetry (study/export/trial_trace.hpp):
//   CODE_TASK_tN_force_time.svg   |F| commanded and sent against trial time,
//                                 each puncture's three phases shaded
//                                 (deformation, yield, friction);
//   CODE_TASK_tN_force_depth.svg  (embroidery) the axial force against the
//                                 needle's depth through one puncture, with
//                                 Eq. (4)'s F1 = alpha x^beta, F_yield, the
//                                 force after the pop (Eq. 5) and mu F_normal
//                                 (Eq. 6) drawn from the scene's parameters;
//   CODE_TASK_tN_glaze_map.svg    (glazing) the glaze thickness map, replayed.
// An existing file is not replaced without --force. Built with the analysis module.
#ifdef HERITAGE_HAVE_ANALYSIS
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "analysis/svg_plot.hpp"
#include "engine/physics/puncture.hpp"
#include "study/cli/commands.hpp"
#include "study/export/trial_trace.hpp"
#include "study/store/study_store.hpp"

namespace heritage::cli {

namespace {

struct PlotTrialArgs {
  std::string db, participant, task, out_dir = ".";
  std::optional<int> trial, puncture;
  bool force = false;
};

analysis::XyPlot force_time_plot(const study::TrialTrace& t, const std::string& name) {
  analysis::XyPlot p;
  p.title = name + ": force against time";
  p.x_label = "trial time [s]";
  p.y_label = "|F| [N]";
  analysis::XySeries commanded{"commanded", {}, false}, sent{"sent", {}, false};
  const auto& samples = t.telemetry.samples;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (t.telemetry.has_force_commanded[i]) commanded.points.emplace_back(samples[i].t_s, glm::length(samples[i].force_commanded_N));
    sent.points.emplace_back(samples[i].t_s, glm::length(samples[i].force_sent_N));
  }
  if (!commanded.points.empty()) p.series.push_back(std::move(commanded));
  p.series.push_back(std::move(sent));
  for (std::size_t k = 0; k < t.punctures.size(); ++k) {
    const auto& ph = t.punctures[k];
    if (!ph.reentry) {
      p.spans.push_back({ph.deformation_s, ph.yield_s, "deformation"});
      p.spans.push_back({ph.yield_s, ph.friction_s, "yield"});
    }
    p.spans.push_back({ph.friction_s, ph.exit_s, "friction"});
    p.vertical.push_back({ph.yield_s, "puncture " + std::to_string(k + 1) + (ph.reentry ? " (re-entry)" : "")});
  }
  return p;
}

// The puncture to draw: the asked one (1-based), else the first with a deformation phase of 3 samples or more.
common::Result<std::size_t> pick_puncture(const study::TrialTrace& t, std::optional<int> asked) {
  if (t.punctures.empty()) return common::bad_input("--task", "", "the trial has no puncture to plot");
  if (asked) {
    if (*asked < 1 || *asked > static_cast<int>(t.punctures.size()))
      return common::bad_input("--puncture", "", "must be between 1 and " + std::to_string(t.punctures.size()));
    return static_cast<std::size_t>(*asked - 1);
  }
  for (std::size_t k = 0; k < t.punctures.size(); ++k) {
    int n = 0;
    for (const auto& s : t.telemetry.samples) n += s.t_s >= t.punctures[k].deformation_s && s.t_s < t.punctures[k].yield_s;
    if (!t.punctures[k].reentry && n >= 3) return k;
  }
  return std::size_t{0};
}

analysis::XyPlot force_depth_plot(const study::TrialTrace& t, std::size_t k, const std::string& name) {
  const auto& ph = t.punctures[k];
  const engine::PunctureParams& q = t.hoop->puncture;
  analysis::XyPlot p;
  p.title = name + ": puncture " + std::to_string(k + 1) + ", force against depth";
  p.x_label = "needle depth below the fabric x [mm]";
  p.y_label = "axial force F_y [N]";
  analysis::XySeries data{"measured", {}, false};
  for (std::size_t i = 0; i < t.telemetry.samples.size(); ++i) {
    const double ts = t.telemetry.samples[i].t_s;
    if (ts >= ph.deformation_s && ts <= ph.exit_s) data.points.emplace_back(1e3 * t.depth_m(i), t.force_N(i).y);
  }
  analysis::XySeries model{"Eq. (4) alpha x^beta", {}, true};
  const double x_yield = engine::physics::yield_depth_m(q);
  for (int i = 0; i <= 40; ++i) {
    const double x = x_yield * i / 40.0;
    model.points.emplace_back(1e3 * x, engine::physics::deformation_force_N(q, x));
  }
  p.series = {std::move(data), std::move(model)};
  p.horizontal = {{q.yield_force_N, "F_yield (Eq. 5)"},
                  {q.yield_force_N - q.drop_force_N, "F_yield - dF, after the pop"},
                  {q.friction_coefficient * q.grip_normal_force_N, "mu F_normal (Eq. 6)"}};
  p.vertical = {{1e3 * x_yield, "x_yield"}};
  return p;
}

analysis::HeatmapPlot glaze_plot(const study::TrialTrace& t, const std::string& name) {
  const auto& g = *t.glaze;
  analysis::HeatmapPlot p;
  std::ostringstream title;
  title.precision(3);
  title << name << ": glaze thickness (replayed; CV " << g.replay_cv;
  if (g.stored_cv) title << ", stored " << *g.stored_cv;
  title << ")";
  p.title = title.str();
  p.x_label = "angle around the vase [deg]";
  p.y_label = "arc fraction, base to rim";
  p.value_label = "thickness [um]";
  p.columns = g.width;
  p.rows = g.height;
  p.x_max = 360.0;
  for (double v : g.thickness_m) p.values.push_back(1e6 * v);
  return p;
}

int run_plot_trial(const PlotTrialArgs& a, Context& ctx) {
  std::error_code ec;
  if (!std::filesystem::is_directory(a.out_dir, ec))
    return ctx.fail(common::bad_input("--out-dir", "", "folder '" + a.out_dir + "' does not exist"));
  auto db = study::store::open_study(a.db, /*read_only=*/true);
  if (!db.ok()) return ctx.fail(db.error());
  auto trace = study::load_trial_trace(*db, a.participant, a.task, a.trial);
  if (!trace.ok()) return ctx.fail(trace.error());
  const std::string name = a.participant + "_" + a.task + "_t" + std::to_string(trace->trial.trial_index);

  std::vector<std::pair<std::filesystem::path, std::string>> files;  // rendered first: nothing is written on bad input
  auto render = [&](const std::string& suffix, auto&& write) -> common::Status {
    std::ostringstream os;
    HERITAGE_TRY(write(os));
    files.emplace_back(std::filesystem::path(a.out_dir) / (name + "_" + suffix + ".svg"), os.str());
    return {};
  };
  common::Status s = render("force_time", [&](std::ostream& os) { return analysis::write_xy_svg(os, force_time_plot(*trace, name)); });
  if (s.ok() && trace->hoop) {
    auto k = pick_puncture(*trace, a.puncture);
    if (!k.ok()) return ctx.fail(k.error());
    s = render("force_depth", [&](std::ostream& os) { return analysis::write_xy_svg(os, force_depth_plot(*trace, *k, name)); });
  }
  if (s.ok() && trace->glaze)
    s = render("glaze_map", [&](std::ostream& os) { return analysis::write_heatmap_svg(os, glaze_plot(*trace, name)); });
  if (!s.ok()) return ctx.fail(s.error());
  for (const auto& [path, text] : files)
    if (!a.force && std::filesystem::exists(path, ec))
      return ctx.fail(common::bad_input("--out-dir", "", "'" + path.string() + "' exists; use --force to replace it"));
  for (const auto& [path, text] : files) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f) return ctx.fail(common::failure(path.string(), "", "cannot write the plot"));
    ctx.out << "wrote " << path.string() << '\n';
  }
  return 0;
}

}  // namespace

void add_plot_commands(CLI::App& app, Context& ctx) {
  auto* plot = app.add_subcommand("plot", "SVG plots of stored study data");
  plot->require_subcommand(1);
  auto args = std::make_shared<PlotTrialArgs>();
  auto* trial = plot->add_subcommand(
      "trial", "One trial's telemetry: force against time with the puncture phases, force against needle depth "
               "(embroidery), the glaze thickness map (glazing)");
  trial->add_option("--db", args->db, "Study database")->required();
  trial->add_option("--participant", args->participant, "Participant code")->required();
  trial->add_option("--task", args->task, "Task id (e.g. embroidery, glazing)")->required();
  trial->add_option("--trial", args->trial, "Trial index (default: the first completed counted trial)");
  trial->add_option("--puncture", args->puncture, "Puncture to draw against depth, 1-based (default: the first with a deformation phase)");
  trial->add_option("--out-dir", args->out_dir, "Folder for the SVG files (default: .)");
  trial->add_flag("--force", args->force, "Replace existing files");
  trial->callback([args, &ctx] { run_plot_trial(*args, ctx); });
}

}  // namespace heritage::cli

#endif  // HERITAGE_HAVE_ANALYSIS
