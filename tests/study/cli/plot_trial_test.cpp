// `heritage plot trial` and `heritage study export --format telemetry-csv`
// on a simulated study, through the real executable. Each SVG is parsed as
// XML (python3's ElementTree) and checked for its marks: the axes and their
// labels, one polyline point per telemetry sample, a shaded span per
// puncture phase, the Eq. (4)-(6) reference lines, one cell per glaze texel.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "study/export/trial_trace.hpp"
#include "study/store/recordings.hpp"
#include "study/store/study_store.hpp"
#include "tests/study/support/simulated_pilot.hpp"

namespace heritage::study {
namespace {

// Counts of an SVG's marks, from a real XML parse.
constexpr const char* kSvgMarks = R"PY(
import json, sys, xml.etree.ElementTree as ET
ns = '{http://www.w3.org/2000/svg}'
root = ET.parse(sys.argv[1]).getroot()
out = {'root': root.tag, 'axes': 0, 'spans': {}, 'vmarks': 0, 'hmarks': 0, 'cells': 0, 'series': [], 'texts': []}
for e in root.iter():
    cls = e.get('class', '').split()
    tag = e.tag.replace(ns, '')
    if tag == 'g' and 'axes' in cls: out['axes'] += len([c for c in e if 'axis' in c.get('class', '')])
    if tag == 'rect' and 'span' in cls: out['spans'][cls[1]] = out['spans'].get(cls[1], 0) + 1
    if tag == 'rect' and 'cell' in cls: out['cells'] += 1
    if tag == 'line' and 'vmark' in cls: out['vmarks'] += 1
    if tag == 'line' and 'hmark' in cls: out['hmarks'] += 1
    if tag == 'polyline' and 'series' in cls:
        out['series'].append({'name': e.get('data-name'), 'declared': int(e.get('data-points')), 'points': len(e.get('points').split())})
    if tag == 'text' and e.text: out['texts'].append(e.text)
print(json.dumps(out))
)PY";

class PlotTrialTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    db_ = scratch() / "s.db";
    ASSERT_NO_FATAL_FAILURE(testing::simulate_pilot(db_, 2, 9, log()));
    auto db = store::open_study(db_, true);
    ASSERT_TRUE(db.ok());
    auto trials = store::telemetry_trials(*db);
    ASSERT_TRUE(trials.ok());
    ASSERT_FALSE(trials->empty());
    code_ = trials->front().participant_code;
    std::ofstream(scratch() / "marks.py") << kSvgMarks;
  }
  testing::CommandResult heritage(const std::string& args) {
    return testing::run_command(testing::heritage_bin().string() + " " + args);
  }
  // Plots `task` into a fresh folder and loads the trace the plots drew; the folder.
  std::filesystem::path plot(const std::string& task, std::optional<TrialTrace>& trace) {
    const auto dir = scratch() / "plots";
    std::filesystem::create_directories(dir);
    const auto r = heritage("plot trial --db " + db_.string() + " --participant " + code_ + " --task " + task + " --out-dir " + dir.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    auto db = store::open_study(db_, true);
    EXPECT_TRUE(db.ok());
    auto t = load_trial_trace(*db, code_, task, std::nullopt);
    EXPECT_TRUE(t.ok());
    if (t.ok()) trace.emplace(std::move(*t));
    return dir;
  }
  nlohmann::json marks(const std::filesystem::path& svg) {
    const auto r = testing::run_command("python3 " + (scratch() / "marks.py").string() + " " + svg.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
  }
  std::filesystem::path db_;
  std::string code_;
};

TEST_F(PlotTrialTest, EmbroideryPlotsMarkEveryPuncturePhaseAndEveryPoint) {
  std::optional<TrialTrace> trace;
  const auto dir = plot("embroidery", trace);
  ASSERT_TRUE(trace.has_value());
  const auto n = static_cast<int>(trace->telemetry.samples.size());
  int first = 0;
  for (const auto& p : trace->punctures) first += !p.reentry;
  ASSERT_GT(first, 0);

  const auto ft = marks(dir / (code_ + "_embroidery_t0_force_time.svg"));
  EXPECT_EQ(ft["root"], "{http://www.w3.org/2000/svg}svg");
  EXPECT_EQ(ft["axes"], 2);
  ASSERT_EQ(ft["series"].size(), 2u) << "commanded and sent";
  for (const auto& s : ft["series"]) {
    EXPECT_EQ(s["points"], n) << "one point per telemetry sample";
    EXPECT_EQ(s["declared"], s["points"]);
  }
  EXPECT_EQ(ft["spans"].value("deformation", 0), first);
  EXPECT_EQ(ft["spans"].value("yield", 0), first);
  EXPECT_EQ(ft["spans"].value("friction", 0), static_cast<int>(trace->punctures.size()));
  EXPECT_EQ(ft["vmarks"], static_cast<int>(trace->punctures.size()));
  const auto texts = ft["texts"].dump();
  EXPECT_NE(texts.find("trial time [s]"), std::string::npos);
  EXPECT_NE(texts.find("|F| [N]"), std::string::npos);

  const auto fd = marks(dir / (code_ + "_embroidery_t0_force_depth.svg"));
  EXPECT_EQ(fd["axes"], 2);
  ASSERT_EQ(fd["series"].size(), 2u) << "measured and Eq. (4)";
  EXPECT_GE(fd["series"][0]["points"].get<int>(), 3);
  EXPECT_EQ(fd["series"][1]["points"], 41);
  EXPECT_EQ(fd["hmarks"], 3) << "F_yield, after the pop, mu F_normal";
  EXPECT_NE(fd["texts"].dump().find("needle depth below the fabric x [mm]"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / (code_ + "_embroidery_t0_glaze_map.svg")));

  // Again: the files exist and are not replaced without --force.
  const auto again = heritage("plot trial --db " + db_.string() + " --participant " + code_ + " --task embroidery --out-dir " + dir.string());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos);
  EXPECT_EQ(heritage("plot trial --db " + db_.string() + " --participant " + code_ + " --task embroidery --force --out-dir " + dir.string()).exit_code, 0);
}

TEST_F(PlotTrialTest, GlazingPlotsTheThicknessMapCellByCell) {
  std::optional<TrialTrace> trace;
  const auto dir = plot("glazing", trace);
  ASSERT_TRUE(trace.has_value());
  const auto map = marks(dir / (code_ + "_glazing_t0_glaze_map.svg"));
  EXPECT_EQ(map["axes"], 2);
  EXPECT_EQ(map["cells"], trace->glaze->width * trace->glaze->height);
  EXPECT_NE(map["texts"].dump().find("thickness [um]"), std::string::npos);
  const auto ft = marks(dir / (code_ + "_glazing_t0_force_time.svg"));
  EXPECT_TRUE(ft["spans"].empty()) << "no punctures in glazing";
  EXPECT_FALSE(std::filesystem::exists(dir / (code_ + "_glazing_t0_force_depth.svg")));
}

TEST_F(PlotTrialTest, BadInputExitsTwoAndWritesNothing) {
  const auto dir = scratch() / "plots";
  std::filesystem::create_directories(dir);
  const auto r = heritage("plot trial --db " + db_.string() + " --participant P-NONE-NONE --task embroidery --out-dir " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const auto p = heritage("plot trial --db " + db_.string() + " --participant " + code_ + " --task embroidery --puncture 999 --out-dir " + dir.string());
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST_F(PlotTrialTest, TelemetryCsvExportHasOneRowPerStoredSample) {
  const auto out = scratch() / "telemetry.csv";
  const auto r = heritage("study export --db " + db_.string() + " --format telemetry-csv --out " + out.string() +
                         " --provenance " + out.string() + ".provenance.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto db = store::open_study(db_, true);
  ASSERT_TRUE(db.ok());
  auto stored = store::stored_telemetry_samples(*db);
  ASSERT_TRUE(stored.ok());
  std::ifstream in(out);
  std::int64_t lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, *stored + 1) << "a header and one row per sample";
  EXPECT_NE(r.output.find(std::to_string(*stored) + " samples"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace heritage::study
