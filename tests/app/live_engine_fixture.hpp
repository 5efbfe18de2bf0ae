// The LiveEngine tests' fixture: the session-test protocol's embroidery
// model, and device samples made tick by tick on the test's thread as the
// servo thread would (a needle moved at 10 mm/s between two points).
#pragma once

#include <algorithm>
#include <memory>

#include <glm/geometric.hpp>

#include "engine/model.hpp"
#include "study/app/live_engine.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {

class LiveEngineFixture : public HeritageTest {
 protected:
  void SetUp() override {
    HeritageTest::SetUp();
    auto protocol = study::load_protocol(source_dir() / "protocols/session-test.json");
    ASSERT_TRUE(protocol.ok());
    auto scene = study::scene_for_task(*protocol, *protocol->find_task("embroidery"), std::nullopt);
    ASSERT_TRUE(scene.ok());
    auto model = engine::Model::build(*scene);
    ASSERT_TRUE(model.ok());
    model_ = std::make_unique<engine::Model>(std::move(model).value());
  }

  // The next tick's sample at p [m], its velocity from the last one.
  engine::DeviceSample at(const glm::dvec3& p) {
    engine::DeviceSample s;
    s.velocity_m_per_s = (p - last_) / 1e-3;
    s.position_m = p;
    s.tick = tick_++;
    s.time_s = static_cast<double>(s.tick) * 1e-3;
    last_ = p;
    return s;
  }
  // Moves the needle linearly from a to b at 10 mm/s; returns the largest |force| [N].
  double move(study::app::LiveEngine& e, const glm::dvec3& a, const glm::dvec3& b) {
    const int n = std::max(1, static_cast<int>(glm::length(b - a) / 1e-5));
    double peak = 0;
    for (int k = 1; k <= n; ++k) peak = std::max(peak, glm::length(e(at(a + (b - a) * (double(k) / n)), 1e-3).force_N));
    return peak;
  }

  std::unique_ptr<engine::Model> model_;
  glm::dvec3 last_{0.0};
  std::uint64_t tick_ = 0;
};

}  // namespace heritage::testing
