// LiveEngine, run tick by tick on this thread as the servo thread would: it
// applies commands in order and acknowledges them, steps only a started,
// unpaused trial, reports the task's end, counts pushes that did not go
// through, and publishes snapshots the reader sees.
#include <gtest/gtest.h>

#include "tests/app/live_engine_fixture.hpp"

namespace heritage::testing {
namespace {

using study::app::EngineCommand;
using study::app::LiveEngine;
using study::app::TrialWorld;

using LiveEngineTest = LiveEngineFixture;

TEST_F(LiveEngineTest, RunsATrialFromStartToTaskDone) {
  study::LoggerChannels channels(1024, 8192);
  LiveEngine engine(channels, 1e-3, 100);
  const glm::dvec3 c = model_->scene().hoop->center_m;
  const glm::dvec3 up(0.0, 3e-3, 0.0), down(0.0, -4e-3, 0.0), shallow(0.0, -0.5e-3, 0.0);
  // No trial: nothing is stepped, no force.
  EXPECT_EQ(glm::length(engine(at(c + up), 1e-3).force_N), 0.0);
  EXPECT_EQ(engine.status().trial_id, 0);

  TrialWorld world(*model_);
  EngineCommand start;
  start.kind = EngineCommand::Kind::start_trial;
  start.world = &world;
  start.trial_id = 42;
  ASSERT_TRUE(engine.send(start));
  EXPECT_FALSE(engine.acknowledged());
  engine(at(c + up), 1e-3);
  EXPECT_TRUE(engine.acknowledged());
  EXPECT_EQ(engine.status().trial_id, 42);

  const auto& stencil = *model_->stencil();
  ASSERT_EQ(stencil.size(), 4u);  // two satin stitches, two punctures each
  auto over = [&](int i) { return c + glm::dvec3(stencil[i].plane_m.x, 0.0, stencil[i].plane_m.y); };
  move(engine, c + up, over(0) + up);
  // A shallow press does not go through: one retry.
  const double shallow_peak = move(engine, over(0) + up, over(0) + shallow);
  move(engine, over(0) + shallow, over(0) + up);
  EXPECT_GT(shallow_peak, 0.05);
  EXPECT_EQ(engine.status().retries, 1);
  EXPECT_EQ(world.state.embroidery->next_target, 0);

  // Paused: zero force and the trial clock stands still.
  EngineCommand pause;
  pause.kind = EngineCommand::Kind::pause;
  ASSERT_TRUE(engine.send(pause));
  const double t_paused = (engine(at(over(0) + up), 1e-3), engine.status().trial_time_s);
  EXPECT_TRUE(engine.status().paused);
  EXPECT_EQ(move(engine, over(0) + up, over(0) + down), 0.0);
  EXPECT_EQ(engine.status().trial_time_s, t_paused);
  move(engine, over(0) + down, over(0) + up);
  EngineCommand resume;
  resume.kind = EngineCommand::Kind::resume;
  ASSERT_TRUE(engine.send(resume));

  for (int i = 0; i < 4; ++i) {
    move(engine, last_, over(i) + up);
    move(engine, over(i) + up, over(i) + down);
    move(engine, over(i) + down, over(i) + up);
  }
  const study::app::LiveStatus s = engine.status();
  EXPECT_TRUE(s.task_done);
  EXPECT_TRUE(s.task_completed);
  EXPECT_EQ(s.retries, 1);
  EXPECT_EQ(world.state.embroidery->next_target, 4);
  EXPECT_EQ(channels.events_dropped(), 0u);
  ASSERT_TRUE(world.frames.refresh());
  EXPECT_EQ(world.frames.front().snapshot.stitched, 4);
  EXPECT_GT(world.frames.front().published_ns, 0);

  // After the task is done the world is left alone: no more ticks counted.
  const std::uint64_t ticks = world.state.tick;
  engine(at(over(3) + up), 1e-3);
  EXPECT_EQ(world.state.tick, ticks);
  EngineCommand stop;
  stop.kind = EngineCommand::Kind::stop_trial;
  ASSERT_TRUE(engine.send(stop));
  engine(at(over(3) + up), 1e-3);
  EXPECT_TRUE(engine.acknowledged());
  EXPECT_EQ(engine.status().trial_id, 0);
  EXPECT_GT(engine.status().ticks, 1000u);
}

}  // namespace
}  // namespace heritage::testing
