// The offscreen GL context the render benchmarks share, created once per
// process by main-like static init of the benchmark program (benchmarks are
// not library code; the context lives as long as the program).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "common/log.hpp"
#include "engine/render/gl_context.hpp"

namespace heritage::render::bench {

inline const GlContext& bench_context() {
  static common::Log log([](const common::LogRecord& r) { std::fprintf(stderr, "%s\n", r.text.c_str()); });
  static std::optional<GlContext> ctx = [] {
    auto c = GlContext::create_offscreen(log);
    if (!c.ok()) {
      std::fprintf(stderr, "no OpenGL 4.5 context: %s\n", c.error().message().c_str());
      std::exit(1);
    }
    return std::optional<GlContext>(std::move(c).value());
  }();
  return *ctx;
}

}  // namespace heritage::render::bench
