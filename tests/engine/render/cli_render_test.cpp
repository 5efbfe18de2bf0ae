// `heritage render` end to end: both shipped scenes give non-trivial PNGs
// (not constant, not clipped), the stereo preview puts two different eyes
// side by side, and bad input is one line, exit code 2, and no file.
#include <cmath>
#include <filesystem>

#include "engine/render/png_writer.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::render {
namespace {

class CliRenderTest : public heritage::testing::HeritageTest {};

std::string scene_path(const char* name) {
  return (heritage::testing::source_dir() / "protocols" / "scenes" / name).string();
}

struct Stats {
  double mean = 0, stddev = 0;
  double clipped_fraction = 0;  // pixels with a channel at 255
  double black_fraction = 0;
};

Stats stats(const PngImage& img, int x0, int x1) {
  Stats s;
  double sum = 0, sum2 = 0;
  std::size_t n = 0, clipped = 0, black = 0;
  for (int y = 0; y < img.height_px; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = &img.rgba[(static_cast<std::size_t>(y) * img.width_px + x) * 4];
      const double l = (p[0] + p[1] + p[2]) / 3.0;
      sum += l;
      sum2 += l * l;
      clipped += (p[0] == 255 || p[1] == 255 || p[2] == 255);
      black += (p[0] == 0 && p[1] == 0 && p[2] == 0);
      ++n;
    }
  s.mean = sum / n;
  s.stddev = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
  s.clipped_fraction = static_cast<double>(clipped) / n;
  s.black_fraction = static_cast<double>(black) / n;
  return s;
}

TEST_F(CliRenderTest, BothScenesGiveNonTrivialPngs) {
  for (const char* name : {"ceramic_glazing.json", "silk_embroidery.json"}) {
    for (const char* shader : {"", "blinn_phong"}) {
      const auto out = scratch() / "out.png";
      std::string cmd = heritage::testing::heritage_bin().string() + " render --scene " + scene_path(name) +
                        " --out " + out.string() + " --width 200 --height 150";
      if (*shader) cmd += std::string(" --shader ") + shader;
      const auto r = heritage::testing::run_command(cmd);
      ASSERT_EQ(r.exit_code, 0) << r.output;
      auto img = read_png_rgba8(out.string());
      ASSERT_TRUE(img.ok()) << img.error().message();
      EXPECT_EQ(img->width_px, 200);
      EXPECT_EQ(img->height_px, 150);
      const Stats s = stats(*img, 0, img->width_px);
      // The flattest measured is the Blinn-Phong silk (stddev 14.8 codes); a
      // constant image has 0.
      EXPECT_GT(s.stddev, 7.0) << name << " " << shader << ": nearly constant";
      EXPECT_LT(s.clipped_fraction, 0.05) << name << " " << shader << ": clipped";
      EXPECT_LT(s.black_fraction, 0.05) << name << " " << shader;
      std::filesystem::remove(out);
    }
  }
}

TEST_F(CliRenderTest, StereoPreviewHasTwoDifferentEyes) {
  const auto out = scratch() / "stereo.png";
  const auto r = heritage::testing::run_command(heritage::testing::heritage_bin().string() + " render --scene " +
                                                scene_path("ceramic_glazing.json") + " --out " + out.string() +
                                                " --width 240 --height 120 --stereo");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto img = read_png_rgba8(out.string());
  ASSERT_TRUE(img.ok());
  const Stats left = stats(*img, 0, 120), right = stats(*img, 120, 240);
  EXPECT_GT(left.stddev, 15.0);
  EXPECT_GT(right.stddev, 15.0);
  // Same scene, slightly different viewpoints: similar but not identical.
  EXPECT_NEAR(left.mean, right.mean, 10.0);
  std::size_t differing = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 120; ++x)
      differing += img->rgba[(static_cast<std::size_t>(y) * 240 + x) * 4] !=
                   img->rgba[(static_cast<std::size_t>(y) * 240 + x + 120) * 4];
  EXPECT_GT(differing, 100u);
}

TEST_F(CliRenderTest, BadInputIsExitTwoAndWritesNothing) {
  const auto out = scratch() / "bad.png";
  const std::string base = heritage::testing::heritage_bin().string() + " render --out " + out.string();
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {" --scene " + scene_path("silk_embroidery.json") + " --shader phong", "--shader"},
      {" --scene " + scene_path("silk_embroidery.json") + " --width 0", "--width"},
      {" --scene " + scene_path("silk_embroidery.json") + " --camera-elevation-deg 95", "--camera-elevation-deg"},
      {" --scene " + (scratch() / "missing.json").string(), "missing.json"},
      {" --scene " + scene_path("silk_embroidery.json") + " --glaze-fraction 1", "has no glazing task"},
      {" --scene " + scene_path("ceramic_glazing.json") + " --glaze-fraction -0.5", "--glaze-fraction"},
  };
  for (const Case& c : cases) {
    const auto r = heritage::testing::run_command(base + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace heritage::render
