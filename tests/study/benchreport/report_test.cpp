// The accuracy-against-time report's writer (study/benchreport) on canned
// Google Benchmark JSON (tests/data/benchreport/): the knob label, the JSON
// reader (aggregates, other knobs, units, a skipped benchmark, bad input),
// the markdown table with its default marked and a knob not measured, and
// the SVG (parsed as XML by python3) with the default's marks.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "study/benchreport/knob_label.hpp"
#include "study/benchreport/report.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::benchreport {
namespace {

std::string canned() {
  std::ifstream in(testing::data_dir() / "benchreport/fabric_grid.json");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const KnobSpec& spec(const std::string& id) {
  for (const auto& k : knob_catalogue())
    if (k.id == id) return k;
  ADD_FAILURE() << "no knob " << id;
  return knob_catalogue().front();
}

TEST(KnobLabelTest, RoundTripsAndRejectsWhatIsNotAKnobLabel) {
  const KnobLabel k{"tangent_map_size", "rgba8", "512 texels", true, "highlight (0-1)"};
  const auto back = parse_knob_label(format_knob_label(k));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->knob, k.knob);
  EXPECT_EQ(back->series, k.series);
  EXPECT_EQ(back->value, k.value);
  EXPECT_TRUE(back->is_default);
  EXPECT_EQ(back->error_unit, k.error_unit);
  EXPECT_FALSE(parse_knob_label(""));
  EXPECT_FALSE(parse_knob_label("fifo, mlocked, CPU 1"));                           // another benchmark's label
  EXPECT_FALSE(parse_knob_label("knob=a; value=1; default=maybe; error_unit=um"));  // default is yes or no
  EXPECT_FALSE(parse_knob_label("knob=a; value=1; error_unit=um"));                 // no default
  EXPECT_FALSE(parse_knob_label("knob=a; value=1; default=no; error_unit=um; colour=red"));
}

TEST(KnobCatalogueTest, EveryKnobOnceWithItsDefinitions) {
  std::set<std::string> ids;
  for (const auto& k : knob_catalogue()) {
    EXPECT_TRUE(ids.insert(k.id).second) << k.id;
    EXPECT_FALSE(k.program.empty() || k.filter.empty() || k.error_definition.empty() || k.cost_definition.empty()) << k.id;
  }
  for (const char* id : {"contact_segments", "fabric_grid", "touch_substeps", "tangent_map_size", "decimal_parsing", "telemetry_rate",
                         "power_fidelity", "glaze_deposition_period"})
    EXPECT_EQ(ids.count(id), 1u) << id;
}

TEST(ReadBenchmarkJsonTest, ReadsTheKnobsRunsSkipsAggregatesAndOtherKnobsConvertsUnits) {
  KnobRun run{spec("fabric_grid"), {}, {}};
  ASSERT_TRUE(read_benchmark_json(canned(), "fabric_grid.json", run).ok());
  EXPECT_TRUE(run.failure.empty());
  ASSERT_EQ(run.points.size(), 3u);  // not the aggregate, not BM_Step_Ceramic, not the contact knob
  EXPECT_EQ(run.points[0].value, "9 x 9 nodes");
  EXPECT_FALSE(run.points[0].is_default);
  EXPECT_DOUBLE_EQ(run.points[0].cost_s, 1.5e-6);  // ns
  EXPECT_DOUBLE_EQ(run.points[1].cost_s, 6.25e-6);  // us
  EXPECT_DOUBLE_EQ(run.points[2].cost_s, 6e-5);     // ms
  EXPECT_TRUE(run.points[1].is_default);
  EXPECT_DOUBLE_EQ(run.points[1].error, 14.0);
  EXPECT_EQ(run.points[1].error_unit, "um");
}

TEST(ReadBenchmarkJsonTest, ASkippedBenchmarkIsAFailureNotAnError) {
  KnobRun run{spec("tangent_map_size"), {}, {}};
  const std::string text = R"({"benchmarks": [{"name": "BM_TangentMapResolution/64/0", "run_type": "iteration",
    "error_occurred": true, "error_message": "no OpenGL 4.5 context", "iterations": 0, "real_time": 0, "time_unit": "ms"}]})";
  ASSERT_TRUE(read_benchmark_json(text, "t.json", run).ok());
  EXPECT_TRUE(run.points.empty());
  EXPECT_NE(run.failure.find("no OpenGL 4.5 context"), std::string::npos) << run.failure;
  KnobRun none{spec("touch_substeps"), {}, {}};
  ASSERT_TRUE(read_benchmark_json(canned(), "c.json", none).ok());
  EXPECT_NE(none.failure.find("no run labelled knob=touch_substeps"), std::string::npos) << none.failure;
}

TEST(ReadBenchmarkJsonTest, BadInputNamesTheFileAndTheField) {
  KnobRun run{spec("fabric_grid"), {}, {}};
  auto s = read_benchmark_json("{not json", "broken.json", run);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().exit_code(), 2);
  EXPECT_NE(s.error().message().find("broken.json"), std::string::npos) << s.error().message();
  s = read_benchmark_json(R"({"benchmarks": [{"name": "BM_FabricGridResolution/9", "real_time": 1, "time_unit": "ns",
    "label": "knob=fabric_grid; value=9; default=no; error_unit=um"}]})", "no_error.json", run);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message().find("benchmarks[BM_FabricGridResolution/9].error"), std::string::npos) << s.error().message();
  s = read_benchmark_json(R"({"benchmarks": [{"name": "B/9", "real_time": 1, "time_unit": "fortnights", "error": 1,
    "label": "knob=fabric_grid; value=9; default=no; error_unit=um"}]})", "unit.json", run);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message().find("time_unit"), std::string::npos) << s.error().message();
}

std::vector<KnobRun> two_runs() {
  std::vector<KnobRun> runs{{spec("fabric_grid"), {}, {}}, {spec("tangent_map_size"), {}, {}}};
  EXPECT_TRUE(read_benchmark_json(canned(), "fabric_grid.json", runs[0]).ok());
  runs[1].failure = "`render_tangent_map_bench` exited with status 1 (it said: no OpenGL 4.5 context)";
  return runs;
}

TEST(WriteReportTest, OneTablePerKnobWithTheDefaultMarkedAndTheFailedKnobSaid) {
  const ReportContext c{"heritage bench report --out r.md", "host, CPU, 2 hardware threads", "2026-12-22T03:10:00Z",
                        "before 1.00, 1.00, 1.00; after 2.00, 1.50, 1.00", "r"};
  std::ostringstream md;
  write_report_markdown(md, c, two_runs());
  const std::string t = md.str();
  for (const std::string& want :
       {std::string("host, CPU, 2 hardware threads"), std::string("2026-12-22T03:10:00Z"), std::string("before 1.00, 1.00, 1.00"),
        spec("fabric_grid").error_definition, spec("fabric_grid").cost_definition,
        std::string("![Fabric grid: error against cost](r/fabric_grid.svg)"),
        std::string("| setting | cost [us] | CPU [us] | error [um] |"),
        std::string("| 9 x 9 nodes | 1.5 | 1.49 | 120.5 |  |"),  // ns shown in the knob's unit (us)
        std::string("| 21 x 21 nodes | 6.25 | 6.2 | 14 | **shipped default** |"),
        std::string("| 65 x 65 nodes | 60 | 60 | 0.75 |  |"),
        std::string("**Not measured:** `render_tangent_map_bench` exited with status 1 (it said: no OpenGL 4.5 context)")})
    EXPECT_NE(t.find(want), std::string::npos) << "missing: " << want << "\n" << t;
  EXPECT_EQ(t.find("tangent_map_size.svg"), std::string::npos) << "no plot for a knob not measured";
  EXPECT_EQ(t.find("65 x 65 nodes | 60 | 60 | 0.75 | **shipped"), std::string::npos);
}

TEST(WriteReportTest, EverySeriesDefaultIsListedAndAManualTimeRunShowsNoCpuTime) {
  KnobRun run{spec("power_fidelity"), {}, {}};
  const std::string text = R"({"benchmarks": [
    {"name": "BM_PowerFidelity/knob:0/setting:256/reference:1024/iterations:1/manual_time", "run_type": "iteration",
     "real_time": 6.0, "cpu_time": 1e-5, "time_unit": "s", "error": 0.05,
     "label": "knob=power_fidelity; series=contact_segments; value=256 segments; default=yes; error_unit=power"},
    {"name": "BM_PowerFidelity/knob:1/setting:21/reference:33/iterations:1/manual_time", "run_type": "iteration",
     "real_time": 6.5, "cpu_time": 1e-5, "time_unit": "s", "error": 0.0,
     "label": "knob=power_fidelity; series=fabric_grid; value=21 nodes per side; default=yes; error_unit=power"}]})";
  ASSERT_TRUE(read_benchmark_json(text, "p.json", run).ok());
  std::ostringstream md;
  write_report_markdown(md, ReportContext{}, {run});
  const std::string t = md.str();
  EXPECT_NE(t.find("| contact_segments, 256 segments; fabric_grid, 21 nodes per side |"), std::string::npos) << t;
  EXPECT_NE(t.find("| contact_segments | 256 segments | 6 | - | 0.05 | **shipped default** |"), std::string::npos) << t;
}

// Counts of the SVG's marks from a real XML parse: series polylines (and the first one's points), vertical
// and horizontal reference lines, dots.
constexpr const char* kSvgMarks = R"PY(
import sys, xml.etree.ElementTree as ET
ns = '{http://www.w3.org/2000/svg}'
r = ET.parse(sys.argv[1]).getroot()
series = [e for e in r.iter(ns + 'polyline') if 'series' in e.get('class', '').split()]
count = lambda tag, c: len([e for e in r.iter(ns + tag) if c in e.get('class', '').split()])
print(len(series), series[0].get('data-points') if series else 0, count('circle', 'point'), count('line', 'vmark'), count('line', 'hmark'))
)PY";

class WriteSvgTest : public testing::HeritageTest {};

TEST_F(WriteSvgTest, PlotsErrorAgainstCostWithTheDefaultMarked) {
  const auto runs = two_runs();
  std::ostringstream svg;
  ASSERT_TRUE(write_knob_svg(svg, runs[0]).ok());
  std::ostringstream failed;
  EXPECT_FALSE(write_knob_svg(failed, runs[1]).ok()) << "nothing to plot";
  std::ofstream(scratch() / "k.svg") << svg.str();
  std::ofstream(scratch() / "marks.py") << kSvgMarks;
  const auto r = testing::run_command("python3 " + (scratch() / "marks.py").string() + " " + (scratch() / "k.svg").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "1 3 3 1 1\n");  // one series of 3 settings with a dot each; the default's two lines
  EXPECT_NE(svg.str().find("shipped default: 21 x 21 nodes"), std::string::npos);
  EXPECT_NE(svg.str().find("log10 error [um]"), std::string::npos);  // every error > 0
  EXPECT_NE(svg.str().find("log10 cost per iteration [us]"), std::string::npos);  // 1.5 to 60 us
}

}  // namespace
}  // namespace heritage::study::benchreport
