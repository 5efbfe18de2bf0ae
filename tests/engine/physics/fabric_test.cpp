// The fabric's displacement field: it follows the needle while pressed, its
// energy never increases without input (at any dt), and it comes to rest.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/physics/fabric.hpp"
#include "engine/physics/puncture.hpp"
#include "tests/engine/physics/test_scenes.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

using namespace testing_scenes;

class FabricTest : public testing::HeritageTest {};

TEST_F(FabricTest, FollowsTheNeedleWhilePressed) {
  const Model model = build(hoop_scene());
  State state = make_state(model);
  step(model, state, sample({0.0, 0.001, 0.0}), 1e-3);
  for (int i = 0; i < 100; ++i) step(model, state, sample({0.0, -0.002, 0.0}), 1e-3);
  ASSERT_EQ(state.puncture->phase, physics::PuncturePhase::deformation);
  const auto& grid = *model.fabric();
  const int centre = grid.nearest_free_node({0.0, 0.0});
  ASSERT_GE(centre, 0);
  // The fabric is where the needle is, and the dent spreads out to the ring.
  EXPECT_DOUBLE_EQ(state.fabric->displacement_m[static_cast<std::size_t>(centre)], -0.002);
  const int n = grid.nodes_per_side();
  const int c = n / 2;
  const double near = state.fabric->displacement_m[static_cast<std::size_t>(grid.index(c + 1, c))];
  const double far = state.fabric->displacement_m[static_cast<std::size_t>(grid.index(c + 5, c))];
  EXPECT_LT(near, far);
  EXPECT_LT(far, 0.0);
  EXPECT_GT(physics::fabric_energy_J(grid, *state.fabric), 0.0);
}

TEST_F(FabricTest, EnergyNeverIncreasesWithoutInput) {
  for (double dt : {1e-4, 1e-3, 0.05}) {
    for (int sweeps : {1, 4}) {
      Scene scene = hoop_scene();
      scene.hoop->fabric.solver_sweeps = sweeps;
      const Model model = build(scene);
      State state = make_state(model);
      const auto& grid = *model.fabric();
      // Dent it with the needle, then take the needle away (the input stops).
      step(model, state, sample({0.01, 0.001, 0.005}), 1e-3);
      for (int i = 0; i < 200; ++i) step(model, state, sample({0.01, -0.0025, 0.005}), 1e-3);
      step(model, state, sample({0.01, 0.01, 0.005}), 1e-3);
      step(model, state, sample({0.01, 0.01, 0.005}), 1e-3);
      ASSERT_EQ(state.puncture->phase, physics::PuncturePhase::approach);
      double e = physics::fabric_energy_J(grid, *state.fabric);
      const double e0 = e;
      ASSERT_GT(e0, 0.0);
      for (int i = 0; i < 3000; ++i) {
        step(model, state, sample({0.01, 0.01, 0.005}), dt);
        const double en = physics::fabric_energy_J(grid, *state.fabric);
        ASSERT_LE(en, e * (1 + 1e-12) + 1e-300) << "dt " << dt << " tick " << i;
        e = en;
      }
      EXPECT_LT(e, 1e-3 * e0) << "dt " << dt;  // it relaxes
    }
  }
}

TEST_F(FabricTest, ComesToRestAndThenCostsNothing) {
  const Model model = build(hoop_scene());
  State state = make_state(model);
  EXPECT_TRUE(state.fabric->resting);
  step(model, state, sample({0.0, 0.001, 0.0}), 1e-3);
  step(model, state, sample({0.0, -0.002, 0.0}), 1e-3);
  EXPECT_FALSE(state.fabric->resting);
  for (int i = 0; i < 20000 && !state.fabric->resting; ++i) step(model, state, sample({0.0, 0.01, 0.0}), 1e-3);
  EXPECT_TRUE(state.fabric->resting);
  for (double w : state.fabric->displacement_m) EXPECT_EQ(w, 0.0);
}

TEST_F(FabricTest, ShaftFrictionDragsTheFabric) {
  const Model model = build(hoop_scene());
  State state = make_state(model);
  step(model, state, sample({0.0, 0.001, 0.0}), 1e-3);
  for (int i = 0; i < 10; ++i) step(model, state, sample({0.0, -0.001 * i, 0.0}), 1e-3);
  for (int i = 0; i < 300; ++i) step(model, state, sample({0.0, -0.01 - 0.00002 * i, 0.0}), 1e-3);
  ASSERT_EQ(state.puncture->phase, physics::PuncturePhase::friction);
  const int centre = model.fabric()->nearest_free_node({0.0, 0.0});
  // Pushing down through the hole, friction pulls the fabric down with it.
  EXPECT_LT(state.fabric->displacement_m[static_cast<std::size_t>(centre)], 0.0);
}

}  // namespace
}  // namespace heritage::engine
