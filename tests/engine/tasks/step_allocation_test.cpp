// step() allocates nothing after make_state(): counted by replacing the global
// operator new in this test binary, over a session that exercises every effect.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/engine/physics/test_scenes.hpp"
#include "tests/support/counting_new.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

using namespace testing_scenes;

class StepAllocationTest : public testing::HeritageTest {};

TEST_F(StepAllocationTest, StepNeverAllocates) {
  auto scene = load_scene(testing::source_dir() / "protocols/scenes/combined_test.json");
  ASSERT_TRUE(scene.ok());
  const Model model = build(*scene);
  State state = make_state(model);
  const glm::dvec3 vase = scene->vase->base_center_m;
  const auto& stencil = *model.stencil();
  std::vector<glm::dvec3> path;
  for (int i = 0; i < 3000; ++i) path.push_back(vase + glm::dvec3(0.044, 0.03, 0.002 * std::sin(i * 1e-2)));
  for (std::size_t k = 0; k < stencil.size(); ++k)
    for (int i = 0; i <= 300; ++i)
      path.push_back(stencil[k].position_m + glm::dvec3(0, 0.002 - 0.009 * std::sin(M_PI * i / 300.0), 0));
  int punctures = 0;
  const long before = testing::g_allocations.load();
  for (const glm::dvec3& p : path) {
    step(model, state, sample(p), 1e-3);
    for (const Event& e : state.events) punctures += e.kind == EventKind::puncture;
    state.events.clear();
  }
  const long after = testing::g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(punctures, static_cast<int>(stencil.size()));
  EXPECT_EQ(state.puncture->holes.size(), stencil.size());
  EXPECT_TRUE(state.embroidery->done);
}

}  // namespace
}  // namespace heritage::engine
