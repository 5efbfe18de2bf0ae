// The shipped scene files as the render tests load them, and render options
// small enough for an ASan build (coarse fabric, small maps).
#pragma once

#include <utility>

#include "engine/render/render_scene.hpp"
#include "engine/scene/scene.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::render::testing {

// protocols/scenes/<name>; a load failure fails the test and yields an empty scene.
inline engine::Scene load_test_scene(const char* name) {
  auto s = engine::load_scene(heritage::testing::source_dir() / "protocols" / "scenes" / name);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message());
  return s.ok() ? std::move(s).value() : engine::Scene{};
}

inline RenderSceneOptions small_render_options() {
  RenderSceneOptions o;
  o.fabric_resolution = 48;
  o.thread_map_resolution = 256;
  o.albedo_width = 128;
  o.albedo_height = 64;
  return o;
}

}  // namespace heritage::render::testing
