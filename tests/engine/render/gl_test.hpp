// The fixture for tests that need an OpenGL 4.5 core context: it creates an
// offscreen one (EGL, else a hidden GLFW window) and skips the test, saying
// why, when the machine has no GL at all.
#pragma once

#include <optional>

#include "engine/render/gl_context.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::render::testing {

class GlTest : public heritage::testing::HeritageTest {
 protected:
  void SetUp() override {
    auto ctx = GlContext::create_offscreen(log());
    if (!ctx.ok()) GTEST_SKIP() << "no OpenGL 4.5 context on this machine: " << ctx.error().message();
    context_.emplace(std::move(ctx).value());
  }
  void TearDown() override {
    context_.reset();
    HeritageTest::TearDown();
  }
  const GlContext& context() const { return *context_; }

 private:
  std::optional<GlContext> context_;
};

}  // namespace heritage::render::testing
