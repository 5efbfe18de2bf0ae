#include "study/benchreport/report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "analysis/svg_plot.hpp"
#include "study/benchreport/knob_label.hpp"

namespace heritage::study::benchreport {

const std::vector<KnobSpec>& knob_catalogue() {
  static const std::vector<KnobSpec> knobs = {
      {"contact_segments", "Contact profile segments", "bench_engine_step", "^BM_ContactProfileResolution/",
       "segments of the sampled vase profile (VaseSpec::profile_samples); the shipped default is ceramic_glazing.json's",
       "largest penetration error |F - F_ref| / k over a 4,000-point press 1 mm deep along the exact normal of the smooth "
       "profile, against a 16,384-segment reference",
       "one engine::step of the vase's rigid contact (one servo tick)"},
      {"fabric_grid", "Fabric grid", "bench_engine_step", "^BM_FabricGridResolution/",
       "nodes per side of the fabric grid (FabricSpec::grid_nodes); the shipped default is silk_embroidery.json's",
       "largest displacement error on a ring of probes 5-30 mm from the needle after 0.5 s pressed 2 mm in, against a "
       "129 x 129 grid solved with 100 sweeps",
       "one engine::step with the needle held in the fabric (one servo tick)"},
      {"glaze_deposition_period", "Glaze deposition period", "bench_engine_step", "^BM_GlazeDepositionPeriod/",
       "how long the ticks' glaze deposits are merged into one footprint at their centroid "
       "(GlazingTaskSpec::deposition_period_s; 0: a deposit every 1 ms step); the shipped default is "
       "ceramic_glazing.json's",
       "largest thickness error of the glaze map after a 20 s glazing path, against a deposit every step, in % of "
       "the map's peak thickness",
       "one engine::step of the glazing scene on that path (one servo tick), contact and deposition"},
      {"touch_substeps", "SimulatedTouch substeps", "bench_haptics", "^BM_SimulatedTouchSubsteps/",
       "integration substeps per 1 ms servo period (SimulatedTouchParams::substeps)",
       "position error of the plant after 1 s of a driven trajectory, against 1,024 substeps",
       "one servo period of SimulatedTouch (begin_tick + end_tick)"},
      {"tangent_map_size", "Tangent-map size", "render_tangent_map_bench", "^BM_TangentMapResolution/",
       "texels per side of the satin thread (tangent) map; series: its GPU storage format. The shipped default is "
       "RenderSceneOptions' (`heritage render`); the live session's participant view bakes 512",
       "mean absolute error of the Kajiya-Kay specular highlight (0-1) at 512 x 512 points over the stencil, the "
       "bilinearly sampled map against the analytic tangent field",
       "baking the map on the CPU"},
      {"decimal_parsing", "Exact-decimal against double parsing", "heritage_bench_anova_accuracy",
       "^BM_SmLs09_(shifted_two_pass|exact_decimal)$",
       "how the response column is read: std::from_chars to double, or exact decimal (parse_decimal, exact centring); "
       "both then shifted two-pass sums. The CSV reader ships exact decimal",
       "relative error of the one-way ANOVA F on NIST StRD SmLs09 (13 constant leading digits) against the certified "
       "value",
       "parsing 18,009 observations from text and fitting the ANOVA"},
      {"telemetry_rate", "Telemetry rate", "study_bench", "^BM_TelemetryRate/",
       "stored telemetry samples per second (the protocol's telemetry.rate_Hz; the logger decimates the 1 kHz servo "
       "stream to it); the shipped default is paper-replication.json's",
       "RMS of |F_sent(t) - F_rec(t)| over an embroidery stitching path driven through engine::step, F_rec linearly "
       "interpolated between the samples the logger stored, against the 1 kHz trace",
       "logging that path's 1 kHz samples through the logger thread into SQLite (synchronous=FULL). The logger "
       "writes one chunk per second at any rate, so a higher rate costs mostly storage, in proportion to the "
       "samples stored, and little time"},
      {"power_fidelity", "Power-sim fidelity", "power_fidelity_bench", "^BM_PowerFidelity/",
       "a fidelity knob in every replicate of `heritage power-sim` on paper-replication.json (series: "
       "contact_segments, ceramic_glazing.json's profile_samples; fabric_grid, silk_embroidery.json's grid_nodes, "
       "which the fast path leaves out; touch_substeps, the protocol's simulation.fidelity.touch_substeps; "
       "glaze_deposition_period, ceramic_glazing.json's deposition_period_s in ms, 1 ms being every step), the "
       "same replicate seeds at every setting, with the embroidery mode effect weakened by --vary "
       "simulation.population.depth_sd_mono_mm=0.47 (the stereo arm's; $HERITAGE_FIDELITY_MONO_SD_MM) so that its "
       "power is mid-range; N and R are the benchmark's ($HERITAGE_FIDELITY_N, $HERITAGE_FIDELITY_R, default 48 "
       "and 30; the blinn_phong ablation override needs 20 in the multimodal arm)",
       "|power - power at the finest setting of the sweep| of the embroidery mode effect (\"mean_error_mm: mode "
       "[embroidery]\"; the benchmark also "
       "reports the power, the replicates whose significance flips and the mean |p - p_ref|)",
       "the CPU time of one replicate, a simulated study and its analysis on the fast path (the run's process CPU "
       "time / R, --jobs 2)"},
  };
  return knobs;
}

namespace {

double seconds_per(const std::string& unit) {
  if (unit == "ns") return 1e-9;
  if (unit == "us") return 1e-6;
  if (unit == "ms") return 1e-3;
  if (unit == "s") return 1.0;
  return 0.0;
}

struct CostScale {
  const char* unit;
  double per_s;
};
// The unit the median cost reads best in.
CostScale cost_scale(const std::vector<KnobPoint>& points) {
  std::vector<double> costs;
  for (const auto& p : points) costs.push_back(p.cost_s);
  std::nth_element(costs.begin(), costs.begin() + static_cast<long>(costs.size() / 2), costs.end());
  const double mid = costs.empty() ? 0.0 : costs[costs.size() / 2];
  if (mid >= 1.0) return {"s", 1.0};
  if (mid >= 1e-3) return {"ms", 1e3};
  if (mid >= 1e-6) return {"us", 1e6};
  return {"ns", 1e9};
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string series_name(const KnobPoint& p) { return p.series.empty() ? "measured" : p.series; }

}  // namespace

common::Status read_benchmark_json(std::string_view text, const std::string& source, KnobRun& run) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("benchmarks") || !j["benchmarks"].is_array())
    return common::bad_input(source, "benchmarks", "not Google Benchmark JSON (no \"benchmarks\" array)");
  std::string skipped;
  for (const auto& b : j["benchmarks"]) {
    if (!b.is_object()) return common::bad_input(source, "benchmarks", "an entry is not an object");
    const std::string name = b.value("name", std::string("?"));
    if (b.value("run_type", std::string("iteration")) == "aggregate") continue;
    if (b.value("error_occurred", false)) {
      if (skipped.empty()) skipped = name + ": " + b.value("error_message", std::string("skipped with an error"));
      continue;
    }
    const auto label = parse_knob_label(b.value("label", std::string()));
    if (!label || label->knob != run.spec.id) continue;
    const std::string field = "benchmarks[" + name + "]";
    if (!b.contains("real_time") || !b["real_time"].is_number())
      return common::bad_input(source, field + ".real_time", "missing or not a number");
    const double per = seconds_per(b.value("time_unit", std::string()));
    if (per == 0) return common::bad_input(source, field + ".time_unit", "missing or not ns, us, ms or s");
    if (!b.contains(kErrorCounter) || !b[kErrorCounter].is_number())
      return common::bad_input(source, field + "." + kErrorCounter, "the knob's error counter is missing or not a number");
    KnobPoint p;
    p.series = label->series;
    p.value = label->value;
    p.is_default = label->is_default;
    p.error = b[kErrorCounter].get<double>();
    p.error_unit = label->error_unit;
    p.cost_s = b["real_time"].get<double>() * per;
    // A manually timed run's cpu_time is only its driving thread's, not the cost's: not shown.
    const bool manual = name.size() >= 12 && name.compare(name.size() - 12, 12, "/manual_time") == 0;
    p.cpu_s = !manual && b.contains("cpu_time") && b["cpu_time"].is_number() ? b["cpu_time"].get<double>() * per : 0.0;
    run.points.push_back(std::move(p));
  }
  if (run.points.empty() && run.failure.empty())
    run.failure = skipped.empty() ? "the benchmark reported no run labelled knob=" + run.spec.id : skipped;
  return {};
}

void write_report_markdown(std::ostream& os, const ReportContext& c, const std::vector<KnobRun>& runs) {
  os << "# Accuracy against time\n\n"
     << "What each accuracy knob costs. For every knob, its benchmark program was run and each setting's error "
        "(against the reference stated) is shown against its cost (the benchmark's real time per iteration). "
        "The shipped default is marked. Costs depend on the machine and on its load, which other processes "
        "shared.\n\n"
     << "- Generated by: `" << c.command << "`\n"
     << "- Machine: " << c.machine << "\n"
     << "- Date (UTC): " << c.date_utc << "\n"
     << "- Load (1, 5, 15 min averages): " << c.load << "\n\n";
  os << "| knob | program | settings measured | shipped default |\n|---|---|---|---|\n";
  for (const auto& r : runs) {
    std::string def;
    for (const auto& p : r.points)
      if (p.is_default) def += (def.empty() ? "" : "; ") + (p.series.empty() ? "" : p.series + ", ") + p.value;
    if (def.empty()) def = "-";
    os << "| [" << r.spec.title << "](#" << r.spec.id << ") | `" << r.spec.program << "` | "
       << (r.failure.empty() ? std::to_string(r.points.size()) : "not measured") << " | " << def << " |\n";
  }
  for (const auto& r : runs) {
    os << "\n<a id=\"" << r.spec.id << "\"></a>\n## " << r.spec.title << "\n\n"
       << "- Setting: " << r.spec.setting << ".\n"
       << "- Error: " << r.spec.error_definition << ".\n"
       << "- Cost: " << r.spec.cost_definition << ".\n"
       << "- Benchmark: `" << r.spec.program << " --benchmark_filter='" << r.spec.filter << "'`\n\n";
    if (!r.failure.empty()) {
      os << "**Not measured:** " << r.failure << "\n";
      continue;
    }
    const CostScale scale = cost_scale(r.points);
    const std::string unit = r.points.front().error_unit;
    os << "![" << r.spec.title << ": error against cost](" << c.svg_folder << "/" << r.spec.id << ".svg)\n\n";
    const bool has_series = std::any_of(r.points.begin(), r.points.end(), [](const KnobPoint& p) { return !p.series.empty(); });
    os << (has_series ? "| series " : "") << "| setting | cost [" << scale.unit << "] | CPU [" << scale.unit << "] | error ["
       << unit << "] | |\n"
       << (has_series ? "|---" : "") << "|---|---:|---:|---:|---|\n";
    for (const auto& p : r.points) {
      if (has_series) os << "| " << series_name(p) << " ";
      os << "| " << p.value << " | " << number(p.cost_s * scale.per_s) << " | " << (p.cpu_s > 0 ? number(p.cpu_s * scale.per_s) : "-") << " | "
         << number(p.error) << " | " << (p.is_default ? "**shipped default**" : "") << " |\n";
    }
  }
}

common::Status write_knob_svg(std::ostream& os, const KnobRun& r) {
  if (r.points.empty()) return common::bad_input(r.spec.id, "points", "no measured setting to plot");
  const CostScale scale = cost_scale(r.points);
  const bool log_y = std::all_of(r.points.begin(), r.points.end(), [](const KnobPoint& p) { return p.error > 0; });
  double lo = r.points.front().cost_s, hi = lo;
  for (const auto& p : r.points) lo = std::min(lo, p.cost_s), hi = std::max(hi, p.cost_s);
  const bool log_x = lo > 0 && hi >= 10 * lo;  // costs over a decade or more
  auto x = [&](double c) { return log_x ? std::log10(c * scale.per_s) : c * scale.per_s; };
  auto y = [&](double e) { return log_y ? std::log10(e) : e; };
  const std::string unit = r.points.front().error_unit;
  analysis::XyPlot plot;
  plot.title = r.spec.title + ": error against cost";
  plot.x_label = (log_x ? "log10 cost per iteration [" : "cost per iteration [") + std::string(scale.unit) + "]";
  plot.y_label = (log_y ? "log10 error [" : "error [") + unit + "]";
  std::map<std::string, std::size_t> index;
  for (const auto& p : r.points) {
    const auto [it, added] = index.emplace(series_name(p), plot.series.size());
    if (added) plot.series.push_back({.name = series_name(p), .points = {}, .dashed = false, .markers = true});
    plot.series[it->second].points.emplace_back(x(p.cost_s), y(p.error));
    if (p.is_default) {
      const std::string what = "shipped default: " + (p.series.empty() ? "" : p.series + ", ") + p.value;
      plot.vertical.push_back({x(p.cost_s), what});
      plot.horizontal.push_back({y(p.error), what + " (error " + number(p.error) + " " + unit + ")"});
    }
  }
  return analysis::write_xy_svg(os, plot);
}

}  // namespace heritage::study::benchreport
