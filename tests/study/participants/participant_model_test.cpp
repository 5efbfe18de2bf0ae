// The simulated participant's motor, perception, population and response
// models, each against its defining property.
#include <boost/random/normal_distribution.hpp>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "study/participants/motor_model.hpp"
#include "study/participants/perception_model.hpp"
#include "study/participants/population.hpp"
#include "study/participants/response_model.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::participants {
namespace {

class ParticipantModelTest : public testing::HeritageTest {};

TEST_F(ParticipantModelTest, FittsTimeGrowsWithDifficulty) {
  FittsLaw f{0.2, 0.15};
  EXPECT_DOUBLE_EQ(f.index_of_difficulty_bits(0.008, 0.002), std::log2(5.0));
  EXPECT_DOUBLE_EQ(f.movement_time_s(0.008, 0.002), 0.2 + 0.15 * std::log2(5.0));
  EXPECT_LT(f.movement_time_s(0.004, 0.002), f.movement_time_s(0.008, 0.002));
  EXPECT_LT(f.movement_time_s(0.008, 0.004), f.movement_time_s(0.008, 0.002));
  EXPECT_DOUBLE_EQ(f.movement_time_s(0.0, 0.002), 0.2);
}

TEST_F(ParticipantModelTest, MinimumJerkStartsAndEndsAtRest) {
  MinimumJerk m{glm::dvec3(0.0), glm::dvec3(0.01, -0.02, 0.005), 0.5};
  EXPECT_EQ(m.position_m(0.0), glm::dvec3(0.0));
  EXPECT_NEAR(glm::length(m.position_m(0.5) - m.to_m), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(m.velocity_m_per_s(0.0)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(m.velocity_m_per_s(0.5)), 0.0, 1e-15);
  // Symmetric bell: halfway in space at halfway in time, peak speed 1.875 D/T there.
  EXPECT_NEAR(glm::length(m.position_m(0.25) - 0.5 * m.to_m), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(m.velocity_m_per_s(0.25)), m.peak_speed_m_per_s(), 1e-12);
  // Velocity is the derivative of position (central difference).
  const double h = 1e-6;
  const glm::dvec3 fd = (m.position_m(0.1 + h) - m.position_m(0.1 - h)) / (2 * h);
  EXPECT_NEAR(glm::length(fd - m.velocity_m_per_s(0.1)), 0.0, 1e-8);
  // Beyond the movement it holds still at the end.
  EXPECT_EQ(m.position_m(2.0), m.position_m(0.5));
}

TEST_F(ParticipantModelTest, EndpointNoiseGrowsWithSpeed) {
  EndpointNoise n{0.2e-3, 4e-3};
  EXPECT_DOUBLE_EQ(n.sd_m(0.0, 1.0), 0.2e-3);
  EXPECT_LT(n.sd_m(0.01, 1.0), n.sd_m(0.01, 0.5));
}

TEST_F(ParticipantModelTest, TremorHasTheRequestedRms) {
  Tremor t;
  t.amplitude_m = 0.1e-3;
  for (size_t i = 0; i < t.phase_rad.size(); ++i) t.phase_rad[i] = 0.7 * static_cast<double>(i);
  double sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) sum2 += t.offset_m(i * 1e-3).x * t.offset_m(i * 1e-3).x;
  // 200 s of three incommensurate sinusoids: the RMS converges to within a few percent.
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.1e-3, 0.05e-3 * 0.1);
}

// The per-tick rotation gives Tremor::offset_m to rounding over a long trial,
// across a pause in the calls (the glazing reach) and after a change of dt.
TEST_F(ParticipantModelTest, TremorTrackFollowsTheTremorToRounding) {
  Tremor t;
  t.amplitude_m = 0.1e-3;
  for (size_t i = 0; i < t.phase_rad.size(); ++i) t.phase_rad[i] = 0.7 * static_cast<double>(i) - 2.0;
  TremorTrack track(t);
  double worst_m = 0;
  auto check = [&](double t_s, double dt_s) {
    const glm::dvec3 d = track.offset_m(t_s, dt_s) - t.offset_m(t_s);
    worst_m = std::max({worst_m, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
  };
  const double dt = 1e-3;
  for (int tick = 0; tick < 300000; ++tick) check(static_cast<double>(tick + 1) * dt, dt);
  for (int tick = 310000; tick < 320000; ++tick) check(static_cast<double>(tick + 1) * dt, dt);
  for (int tick = 0; tick < 10000; ++tick) check(400.0 + tick * 0.5e-3, 0.5e-3);
  // The reference's own sine arguments reach ~2e4 rad and are rounded to a
  // few 1e-12 rad (t itself to ~1e-14 s); on components of ~8e-5 m that is
  // ~1e-15 m per axis. Agreement within 1e-14 m (1e-10 of the RMS) is rounding.
  EXPECT_LT(worst_m, 1e-14) << worst_m;
  EXPECT_GT(glm::length(track.offset_m(0.0123, dt)), 0.0);
}

TEST_F(ParticipantModelTest, WeberDetectionHasAnAbsoluteFloor) {
  PerceptionParams p;
  p.weber_fraction = 0.1;
  p.min_detectable_force_N = 0.05;
  EXPECT_FALSE(force_change_detected(p, 1.0, 0.95));
  EXPECT_TRUE(force_change_detected(p, 1.0, 0.85));
  EXPECT_FALSE(force_change_detected(p, 0.1, 0.06));  // 40 % but below the floor
}

TEST_F(ParticipantModelTest, StreamsAreIndependentOfOrder) {
  Rng a = participant_stream(42, 7, 1);
  Rng b = participant_stream(42, 7, 1);
  Rng c = participant_stream(42, 8, 1);
  Rng d = participant_stream(43, 7, 1);
  const auto first = a();
  EXPECT_EQ(first, b());
  EXPECT_NE(first, c());
  EXPECT_NE(first, d());
}

TEST_F(ParticipantModelTest, TraitsRespectFloorsAndAreReproducible) {
  Population p;
  p.push_speed_m_per_s = {1e-3, 10e-3, 0.5e-3};  // wide: many draws hit the floor
  Rng r1 = participant_stream(1, 1, 0), r2 = participant_stream(1, 1, 0);
  for (int i = 0; i < 200; ++i) {
    const Traits t1 = draw_traits(p, r1);
    const Traits t2 = draw_traits(p, r2);
    EXPECT_GE(t1.push_speed_m_per_s, 0.5e-3);
    EXPECT_EQ(t1.push_speed_m_per_s, t2.push_speed_m_per_s);
    EXPECT_LE(t1.contact_anchoring, 1.0);
  }
}

TEST_F(ParticipantModelTest, PopulationParsesUnitsAndRefusesUnknownKeys) {
  auto sim = nlohmann::json::parse(R"({"population": {"push_speed_mm_per_s": {"mean": 5, "sd": 1}},
                                        "ablation": {"depth_noise_scale": 0}})");
  auto p = parse_population(sim, "p.json");
  ASSERT_TRUE(p.ok()) << p.error().message();
  EXPECT_DOUBLE_EQ(p->push_speed_m_per_s.mean, 5e-3);
  EXPECT_DOUBLE_EQ(p->push_speed_m_per_s.sd, 1e-3);
  EXPECT_DOUBLE_EQ(p->depth_noise_scale, 0.0);

  auto bad = parse_population(nlohmann::json::parse(R"({"population": {"push_sped_mm_per_s": {"mean": 5}}})"), "p.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field, "/simulation/population/push_sped_mm_per_s");
  auto neg = parse_population(nlohmann::json::parse(R"({"population": {"tlx_noise": {"mean": 1, "sd": -1}}})"), "p.json");
  ASSERT_FALSE(neg.ok());
  EXPECT_EQ(neg.error().field, "/simulation/population/tlx_noise/sd");
}

// The simulated Touch's substeps: unset by default, a whole number in [1, 64]
// (given as 8 or, as --vary writes it, 8.0).
TEST_F(ParticipantModelTest, FidelityTouchSubstepsIsAWholeNumberOfSteps) {
  auto none = parse_population(nlohmann::json::parse(R"({"population": {}})"), "p.json");
  ASSERT_TRUE(none.ok()) << none.error().message();
  EXPECT_FALSE(none->touch_substeps.has_value());
  for (const char* text : {R"({"fidelity": {"touch_substeps": 4}})", R"({"fidelity": {"touch_substeps": 4.0}})"}) {
    auto p = parse_population(nlohmann::json::parse(text), "p.json");
    ASSERT_TRUE(p.ok()) << p.error().message();
    EXPECT_EQ(p->touch_substeps, 4);
  }
  for (const char* text : {R"({"fidelity": {"touch_substeps": 2.5}})", R"({"fidelity": {"touch_substeps": 0}})",
                           R"({"fidelity": {"touch_sub_steps": 4}})"}) {
    auto p = parse_population(nlohmann::json::parse(text), "p.json");
    ASSERT_FALSE(p.ok()) << text;
    EXPECT_NE(p.error().field.find("/simulation/fidelity"), std::string::npos) << p.error().field;
  }
}

TEST_F(ParticipantModelTest, TlxAnswersAreQuantisedAndWeightsSumTo15) {
  Traits t;
  t.tlx_noise = 20;
  ResponseContext ctx;
  ctx.task = engine::TaskKind::embroidery;
  ctx.experience.camera_checks = 12;
  ctx.experience.error_fraction = 0.3;
  ctx.targets = 20;
  Rng rng = participant_stream(5, 5, 5);
  for (int i = 0; i < 100; ++i) {
    const TlxAnswer a = answer_tlx(ctx, t, rng);
    std::array<int, 6> weights{};
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j) {
        const int c = a.choose(i, j);
        EXPECT_TRUE(c == i || c == j);
        ++weights[static_cast<size_t>(c)];
      }
    int total = 0;
    for (size_t k = 0; k < 6; ++k) {
      EXPECT_GE(a.ratings[k], 0);
      EXPECT_LE(a.ratings[k], 100);
      EXPECT_EQ(a.ratings[k] % 5, 0);
      EXPECT_LE(weights[k], 5);
      total += weights[k];
    }
    EXPECT_EQ(total, 15);
  }
}

TEST_F(ParticipantModelTest, FrustrationFollowsChecksAndRetries) {
  Traits t;
  t.tlx_noise = 0;
  ResponseContext calm, troubled;
  calm.targets = troubled.targets = 20;
  troubled.experience.camera_checks = 20;
  troubled.experience.retries = 4;
  Rng r1 = participant_stream(1, 2, 3), r2 = participant_stream(1, 2, 3);
  EXPECT_GT(answer_tlx(troubled, t, r1).ratings[5], answer_tlx(calm, t, r2).ratings[5]);
}

TEST_F(ParticipantModelTest, BlinnPhongSilkRatesLessRealistic) {
  Traits t;
  ResponseContext kk, bp;
  kk.task = bp.task = engine::TaskKind::embroidery;
  kk.shader = engine::ShadingModel::kajiya_kay;
  bp.shader = engine::ShadingModel::blinn_phong;
  double sum_kk = 0, sum_bp = 0;
  Rng rng = participant_stream(9, 9, 9);
  for (int i = 0; i < 400; ++i) {
    const int a = answer_realism(kk, t, rng), b = answer_realism(bp, t, rng);
    EXPECT_GE(a, 1);
    EXPECT_LE(a, 7);
    sum_kk += a;
    sum_bp += b;
  }
  EXPECT_GT(sum_kk / 400, sum_bp / 400 + 1.5);
}

}  // namespace
}  // namespace heritage::study::participants
