// Frame timing: the interactive window's frame-time log (preallocated,
// counts drops once full, writes CSV) and the GL_TIME_ELAPSED pass timer.
#include <chrono>
#include <fstream>
#include <sstream>

#include "engine/render/frame_time_log.hpp"
#include "engine/render/gpu_timer.hpp"
#include "engine/render/offscreen_target.hpp"
#include "engine/render/png_writer.hpp"
#include "tests/engine/render/gl_test.hpp"

namespace heritage::render {
namespace {

class FrameTimeLogTest : public heritage::testing::HeritageTest {};

TEST_F(FrameTimeLogTest, KeepsCapacityCountsDropsAndWritesCsv) {
  FrameTimeLog log(4);
  for (int i = 0; i < 6; ++i) log.record({static_cast<std::uint64_t>(i), 10.0 + i, 2.0});
  EXPECT_EQ(log.rows().size(), 4u);
  EXPECT_EQ(log.dropped(), 2u);
  EXPECT_DOUBLE_EQ(log.median_interval_ms(), 12.0);  // of 10, 11, 12, 13 (nearest rank)
  EXPECT_DOUBLE_EQ(log.p99_interval_ms(), 13.0);
  const auto path = (scratch() / "frames.csv").string();
  ASSERT_TRUE(log.write_csv(path).ok());
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().substr(0, 38), "frame,frame_interval_ms,gpu_pass_ms\n0,");
  EXPECT_FALSE(log.write_csv((scratch() / "no" / "such" / "dir.csv").string()).ok());
}

TEST_F(FrameTimeLogTest, RecordPresentLogsIntervalsBetweenPresents) {
  FrameTimeLog log(8);
  const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::seconds(100);
  log.record_present(t0, std::nullopt);  // starts the clock only
  EXPECT_TRUE(log.rows().empty());
  log.record_present(t0 + std::chrono::microseconds(8333), std::nullopt);
  log.record_present(t0 + std::chrono::microseconds(16666 + 4000), 1.5);
  ASSERT_EQ(log.rows().size(), 2u);
  EXPECT_EQ(log.frames_presented(), 3u);
  EXPECT_EQ(log.rows()[0].frame, 0u);
  EXPECT_NEAR(log.rows()[0].frame_interval_ms, 8.333, 1e-9);
  EXPECT_EQ(log.rows()[0].gpu_pass_ms, -1.0);
  EXPECT_EQ(log.rows()[1].frame, 1u);
  EXPECT_NEAR(log.rows()[1].frame_interval_ms, 12.333, 1e-9);
  EXPECT_EQ(log.rows()[1].gpu_pass_ms, 1.5);
}

class GpuTimerTest : public testing::GlTest {};

TEST_F(GpuTimerTest, TimesEachPassAndRingsWithoutStalling) {
  OffscreenTarget target(64, 64, ColorFormat::rgba8);
  target.bind();
  GpuTimer timer("clear");
  for (int i = 0; i < 10; ++i) {  // more passes than the ring holds
    timer.begin();
    glClearColor(0.1f * i, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    timer.end();
    timer.collect(false);
  }
  timer.collect(true);
  EXPECT_EQ(timer.samples_ns().size(), 10u);
  EXPECT_EQ(timer.collected(), 10u);
  ASSERT_TRUE(timer.latest_ms().has_value());
  EXPECT_EQ(*timer.latest_ms(), static_cast<double>(timer.samples_ns().back()) * 1e-6);
  ASSERT_TRUE(timer.median_ms().has_value());
  EXPECT_GE(*timer.median_ms(), 0.0);
  // The last clear (red 0.9) is what the target holds; PNG round trip keeps it.
  const auto px = target.read_rgba8();
  EXPECT_NEAR(px[0], 230, 1);
  const auto path = (scratch() / "clear.png").string();
  ASSERT_TRUE(write_png_rgba8(path, 64, 64, px).ok());
  auto back = read_png_rgba8(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->rgba, px);
  EXPECT_FALSE(write_png_rgba8((scratch() / "missing" / "x.png").string(), 64, 64, px).ok());
}

}  // namespace
}  // namespace heritage::render
