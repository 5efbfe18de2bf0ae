// The accuracy-against-time report (`heritage bench report`): for each
// simulator, renderer, analysis and storage knob, the benchmark program that
// sweeps it, its runs read back from Google Benchmark's JSON (the naming of
// knob_label.hpp), one markdown table per knob and one SVG plotting error
// against cost with the shipped default marked. Pure: running the programs
// and writing the files is the CLI's (study/cli/bench_commands.cpp).
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.hpp"

namespace heritage::study::benchreport {

struct KnobSpec {
  std::string id;                // the label's knob= value and the SVG's file name
  std::string title;             // "Fabric grid"
  std::string program;           // the benchmark program (bench/ beside the executable)
  std::string filter;            // its --benchmark_filter regex
  std::string setting;           // what the setting is
  std::string error_definition;  // what the error is, against which reference
  std::string cost_definition;   // what one timed iteration is
};
// Every knob the report covers, in report order.
const std::vector<KnobSpec>& knob_catalogue();

struct KnobPoint {
  std::string series;       // empty: the knob's one series
  std::string value;        // the setting
  bool is_default = false;  // the shipped default
  double error = 0;         // in error_unit
  std::string error_unit;
  double cost_s = 0;        // real time per iteration [s]: the cost
  double cpu_s = 0;         // CPU time per iteration of the benchmark's main thread [s] (0: not reported, or
                            // a manually timed run, whose CPU time is not the cost's)
};

struct KnobRun {
  KnobSpec spec;
  std::vector<KnobPoint> points;
  std::string failure;  // non-empty: the benchmark did not run; why
};

// Reads one program's JSON output (text, named `source` in errors) into
// run.points: every non-aggregate benchmark whose label is a knob label for
// run.spec.id. A benchmark that skipped with an error sets run.failure when
// no point was read. Bad input when the text is not Google Benchmark JSON,
// or a knob's run has no real_time, time_unit or error counter.
common::Status read_benchmark_json(std::string_view text, const std::string& source, KnobRun& run);

struct ReportContext {
  std::string command;     // how the report was made
  std::string machine;     // host, CPU model and cores
  std::string date_utc;    // ISO 8601
  std::string load;        // the load average before and after
  std::string svg_folder;  // where the SVGs are, relative to the markdown file
};

// The markdown: the context, then per knob its definitions, its plot and a
// table (series, setting, cost, CPU time, error, default), or why it was not
// measured.
void write_report_markdown(std::ostream& os, const ReportContext& context, const std::vector<KnobRun>& runs);

// Error against cost, one line per series with a dot per setting, the default
// marked by a vertical and a horizontal line. The error axis is log10 when
// every error is > 0, the cost axis when the costs span a decade or more.
// Bad input when the run has no point.
common::Status write_knob_svg(std::ostream& os, const KnobRun& run);

}  // namespace heritage::study::benchreport
