// `heritage bench report` through the real executable, on a folder of
// stand-in benchmark programs (shell scripts: one writes the canned Google
// Benchmark JSON of tests/data/benchreport/ to its --benchmark_out, one fails
// as a render benchmark without GL does): the report and the SVG of the knob
// measured, the failed and the unbuilt knobs said in the report, --force;
// bad input exits 2 and writes nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "tests/support/fixture.hpp"

namespace heritage {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class BenchReportCliTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    bench_ = scratch() / "bench";
    std::filesystem::create_directories(bench_);
    script("bench_engine_step",
           "for a in \"$@\"; do case \"$a\" in --benchmark_out=*) out=\"${a#--benchmark_out=}\";; esac; done\n"
           "echo running \"$@\"\ncat '" + (testing::data_dir() / "benchreport/fabric_grid.json").string() + "' > \"$out\"\n");
    script("bench_haptics", "echo 'no OpenGL 4.5 context: EGL_NOT_INITIALIZED' >&2\nexit 1\n");
    out_ = scratch() / "docs" / "r.md";
    std::filesystem::create_directories(out_.parent_path());
  }
  void script(const std::string& name, const std::string& body) {
    const auto p = bench_ / name;
    std::ofstream(p) << "#!/bin/sh\n" << body;
    ::chmod(p.c_str(), 0755);
  }
  testing::CommandResult report(const std::string& extra) {
    return testing::run_command(testing::heritage_bin().string() + " bench report --bench-dir " + bench_.string() + " " + extra);
  }
  std::filesystem::path bench_, out_;
};

TEST_F(BenchReportCliTest, WritesTheReportAndOneSvgPerKnobMeasured) {
  const auto r = report("--out " + out_.string() + " --knob fabric_grid --knob touch_substeps --knob contact_segments --knob tangent_map_size");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = read(out_);
  EXPECT_NE(md.find("| 21 x 21 nodes | 6.25 | 6.2 | 14 | **shipped default** |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 256 segments |"), std::string::npos) << md;  // the same program's other knob, one run each
  EXPECT_NE(md.find("**Not measured:** `bench_haptics` exited with status 1 (it said: no OpenGL 4.5 context: EGL_NOT_INITIALIZED)"),
            std::string::npos) << md;
  EXPECT_NE(md.find("**Not measured:** `render_tangent_map_bench` is not built in"), std::string::npos) << md;
  EXPECT_NE(md.find("Load (1, 5, 15 min averages): before "), std::string::npos) << md;
  EXPECT_TRUE(std::filesystem::exists(scratch() / "docs/r/fabric_grid.svg"));
  EXPECT_TRUE(std::filesystem::exists(scratch() / "docs/r/contact_segments.svg"));
  EXPECT_FALSE(std::filesystem::exists(scratch() / "docs/r/touch_substeps.svg"));
  EXPECT_FALSE(std::filesystem::exists(scratch() / "docs/r/tangent_map_size.svg"));
  for (const auto& e : std::filesystem::directory_iterator(scratch() / "docs"))
    EXPECT_EQ(e.path().filename().string().find(".writing-"), std::string::npos) << "temporary left: " << e.path();

  const auto again = report("--out " + out_.string() + " --knob fabric_grid");
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("exists; use --force"), std::string::npos) << again.output;
  EXPECT_EQ(read(out_), md) << "unchanged without --force";
  const auto forced = report("--out " + out_.string() + " --knob fabric_grid --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(read(out_).find("contact_segments"), std::string::npos) << "replaced by the fabric-only report";
}

TEST_F(BenchReportCliTest, BadInputExitsTwoAndWritesNothing) {
  for (const std::string& args : {"--out " + out_.string() + " --knob no_such_knob", "--out " + (scratch() / "r.txt").string(),
                                  "--out " + (scratch() / "missing/r.md").string()}) {
    const auto r = report(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
  }
  EXPECT_EQ(report("").exit_code, 2) << "--out is required";
  EXPECT_TRUE(std::filesystem::is_empty(scratch() / "docs"));
  EXPECT_FALSE(std::filesystem::exists(scratch() / "r.txt"));
}

TEST_F(BenchReportCliTest, NoProgramBuiltIsAFailureAndWritesNothing) {
  const auto r = testing::run_command(testing::heritage_bin().string() + " bench report --bench-dir " +
                                      (scratch() / "empty").string() + " --out " + out_.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no benchmark programs built"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out_));
}

}  // namespace
}  // namespace heritage
