// Per-eye drawing into a viewport and the side-by-side stereo preview
// (eye_draw.hpp), which `heritage render --stereo` and the session app share:
// one eye stays inside its rectangle, and each half of the preview is that
// eye drawn on its own (to llvmpipe's rounding).
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "engine/render/eye_draw.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/offscreen_target.hpp"
#include "tests/engine/render/gl_test.hpp"
#include "tests/engine/render/test_scenes.hpp"

namespace heritage::render {
namespace {

class EyeDrawTest : public testing::GlTest {
 protected:
  void SetUp() override {
    GlTest::SetUp();
    if (IsSkipped()) return;
    const RenderScene rs =
        build_render_scene(testing::load_test_scene("ceramic_glazing.json"), {}, testing::small_render_options());
    auto r = Renderer::create(rs);
    ASSERT_TRUE(r.ok()) << r.error().message();
    renderer_ = std::move(r).value();
    RenderRequest req;
    req.width_px = kWidth;
    req.height_px = kHeight;
    req.stereo = true;
    view_ = resolve_view(rs, req);
  }
  void TearDown() override {
    renderer_.reset();  // its GL objects go while the context is still there
    GlTest::TearDown();
  }
  static constexpr int kWidth = 96, kHeight = 48;
  std::unique_ptr<Renderer> renderer_;
  OrbitCameraAndLight view_;
};

// The RGBA of columns [x0, x1) of a top-row-first image `width` wide.
std::vector<std::uint8_t> columns(const std::vector<std::uint8_t>& rgba, int width, int x0, int x1) {
  std::vector<std::uint8_t> out;
  const int height = static_cast<int>(rgba.size()) / (4 * width);
  for (int y = 0; y < height; ++y)
    out.insert(out.end(), rgba.begin() + (y * width + x0) * 4, rgba.begin() + (y * width + x1) * 4);
  return out;
}

TEST_F(EyeDrawTest, OneEyeStaysInsideItsViewport) {
  OffscreenTarget target(kWidth, kHeight, ColorFormat::rgba8);
  target.bind();
  glClearColor(1.0f, 0.0f, 1.0f, 1.0f);  // a marker no shaded pixel has
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Viewport whole{0, 0, kWidth, kHeight};
  const auto eyes = side_by_side_eye_views(view_.camera, whole);
  const Viewport right{kWidth / 2, 0, kWidth / 2, kHeight};
  ASSERT_TRUE(draw_eye(*renderer_, eyes[1], view_.light, right).ok());
  EXPECT_FALSE(glIsEnabled(GL_SCISSOR_TEST));
  const std::vector<std::uint8_t> px = target.read_rgba8();
  int marker_left = 0, marker_right = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const std::uint8_t* p = &px[static_cast<std::size_t>((y * kWidth + x) * 4)];
      const bool marker = p[0] == 255 && p[1] == 0 && p[2] == 255;
      (x < kWidth / 2 ? marker_left : marker_right) += marker ? 1 : 0;
    }
  EXPECT_EQ(marker_left, kWidth / 2 * kHeight);  // untouched: neither cleared nor drawn
  EXPECT_EQ(marker_right, 0);                    // all cleared to the background or shaded
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

TEST_F(EyeDrawTest, EachHalfOfTheSideBySidePreviewIsThatEyeAlone) {
  const Viewport whole{0, 0, kWidth, kHeight};
  const auto eyes = side_by_side_eye_views(view_.camera, whole, 0.063f);
  OffscreenTarget pair(kWidth, kHeight, ColorFormat::rgba8);
  pair.bind();
  ASSERT_TRUE(draw_stereo_side_by_side(*renderer_, eyes, view_.light, whole).ok());
  GLint vp[4] = {};
  glGetIntegerv(GL_VIEWPORT, vp);
  EXPECT_EQ(vp[2], kWidth);  // the whole viewport again
  const std::vector<std::uint8_t> both = pair.read_rgba8();
  std::vector<std::uint8_t> halves[2];
  for (int k = 0; k < 2; ++k) {
    OffscreenTarget one(kWidth / 2, kHeight, ColorFormat::rgba8);
    one.bind();
    ASSERT_TRUE(draw_eye(*renderer_, eyes[static_cast<std::size_t>(k)], view_.light, {0, 0, kWidth / 2, kHeight}).ok());
    halves[k] = one.read_rgba8();
    const std::vector<std::uint8_t> half = columns(both, kWidth, k * kWidth / 2, (k + 1) * kWidth / 2);
    ASSERT_EQ(half.size(), halves[k].size());
    int max_diff = 0, differing = 0;
    for (std::size_t i = 0; i < half.size(); ++i) {
      const int d = std::abs(int(half[i]) - int(halves[k][i]));
      max_diff = std::max(max_diff, d);
      differing += d > 0 ? 1 : 0;
    }
    // Measured: at most 1 code in 1 of the 9216 channels (llvmpipe rounds
    // an attribute a hair differently at another window position).
    EXPECT_LE(max_diff, 2) << "eye " << k;
    EXPECT_LE(differing, 10) << "eye " << k;
  }
  // The eyes see the vase from 63 mm apart: the halves differ.
  EXPECT_NE(halves[0], halves[1]);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace
}  // namespace heritage::render
