// One servo tick: a simulated participant's trial (study/participants,
// ServoCore::tick with engine::step) and the live session's engine path
// (LiveEngine bound into ServoCore, as a live session builds it), fed the same
// hand commands tick by tick, send bit-identical forces, in both arms and
// both tasks.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include <glm/geometric.hpp>

#include "common/seqlock.hpp"
#include "engine/haptics/servo_loop.hpp"
#include "engine/haptics/simulated_touch.hpp"
#include "engine/model.hpp"
#include "study/app/hand_devices.hpp"
#include "study/app/live_engine.hpp"
#include "study/participants/population.hpp"
#include "study/participants/trial_runner.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {
namespace {

namespace hx = engine::haptics;
using study::participants::TickTrace;

bool same_bits(const glm::dvec3& a, const glm::dvec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class ServoEquivalenceTest : public HeritageTest, public ::testing::WithParamInterface<std::tuple<const char*, bool>> {
 protected:
  void SetUp() override {
    HeritageTest::SetUp();
    auto protocol = study::load_protocol(source_dir() / "protocols/session-test.json");
    ASSERT_TRUE(protocol.ok()) << protocol.error().message();
    protocol_ = std::move(protocol).value();
  }

  // The live path: the session's ServoCore around a LiveEngine with one trial
  // started, driven by the recorded hand commands; the forces it sent.
  std::vector<glm::dvec3> replay_live(const engine::Model& model, const std::vector<TickTrace>& trace, bool haptics) {
    common::Seqlock<study::app::HandInput> hand;
    hand.store({trace.front().hand_m, 0});
    hx::SimulatedTouchParams touch_params;
    touch_params.home_position_m = trace.front().hand_m;
    hx::SimulatedTouch touch(touch_params);
    touch.set_hand_target(touch_params.home_position_m);
    study::app::MouseDevice mouse(hand, hx::touch_limits().servo_period_s);
    hx::Device& device = haptics ? static_cast<hx::Device&>(touch) : static_cast<hx::Device&>(mouse);

    study::LoggerChannels channels(1 << 12, 1 << 12);
    study::app::LiveEngine live(channels, device.limits().servo_period_s, protocol_.telemetry_rate_Hz);
    hx::ServoCore core(device, hx::bind_step(live), hx::SafetyParams::for_device(device.limits()),
                       hx::PassivityParams::for_device(device.limits(), haptics && protocol_.haptics.passivity_control));
    live.set_core(&core);
    study::app::TrialWorld world(model);
    study::app::EngineCommand start;
    start.kind = study::app::EngineCommand::Kind::start_trial;
    start.world = &world;
    start.trial_id = 1;
    EXPECT_TRUE(live.send(start));

    std::vector<glm::dvec3> sent;
    sent.reserve(trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) {
      const TickTrace& in = trace[k];
      touch.set_hand_target(in.hand_m, in.hand_velocity_m_per_s);
      touch.set_buttons(in.buttons);
      hand.store({in.hand_m, in.buttons});
      core.tick(static_cast<double>(k) * core.period_s());
      sent.push_back(core.last().sent_force_N);
    }
    return sent;
  }

  study::Protocol protocol_;
};

TEST_P(ServoEquivalenceTest, SimulatedAndLiveTrialsSendIdenticalForces) {
  const auto [task_id, haptics] = GetParam();
  const study::Task* task = protocol_.find_task(task_id);
  ASSERT_NE(task, nullptr);
  auto scene = study::scene_for_task(protocol_, *task, std::nullopt);
  ASSERT_TRUE(scene.ok()) << scene.error().message();
  // The brush aims at the surface itself, so that the vase pushes back and
  // the glazing trials compare forces, not zeros.
  if (scene->glazing) scene->glazing->target_distance_m = 0.0;
  auto model = engine::Model::build(*scene);
  ASSERT_TRUE(model.ok()) << model.error().message();
  auto population = study::participants::parse_population(protocol_.simulation, "session-test.json");
  ASSERT_TRUE(population.ok()) << population.error().message();

  study::participants::Rng traits_rng = study::participants::participant_stream(protocol_.seed, 3, 0);
  std::vector<TickTrace> trace;
  study::participants::TrialSetup setup;
  setup.model = &*model;
  setup.arm.haptics = haptics;
  setup.arm.passivity_control = protocol_.haptics.passivity_control;
  setup.traits = study::participants::draw_traits(*population, traits_rng);
  setup.telemetry_rate_Hz = protocol_.telemetry_rate_Hz;
  setup.trace = &trace;
  study::participants::Rng rng = study::participants::participant_stream(protocol_.seed, 3, 1000);
  const auto outcome = study::participants::run_trial(setup, rng);
  ASSERT_EQ(trace.size(), outcome.ticks);
  ASSERT_GT(trace.size(), 1000u);

  const std::vector<glm::dvec3> live = replay_live(*model, trace, haptics);
  ASSERT_EQ(live.size(), trace.size());
  std::size_t nonzero = 0;
  for (std::size_t k = 0; k < trace.size(); ++k) {
    ASSERT_TRUE(same_bits(live[k], trace[k].sent_force_N))
        << "tick " << k << ": live (" << live[k].x << ", " << live[k].y << ", " << live[k].z << ") N, simulated ("
        << trace[k].sent_force_N.x << ", " << trace[k].sent_force_N.y << ", " << trace[k].sent_force_N.z << ") N";
    if (glm::length(live[k]) > 0.01) ++nonzero;
  }
  // The trial touched something: the comparison is not of two zero sequences.
  EXPECT_GT(nonzero, 100u);
}

INSTANTIATE_TEST_SUITE_P(ArmsAndTasks, ServoEquivalenceTest,
                         ::testing::Combine(::testing::Values("glazing", "embroidery"), ::testing::Bool()),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param)) +
                                  (std::get<1>(info.param) ? "_multimodal" : "_visual");
                         });

}  // namespace
}  // namespace heritage::testing
