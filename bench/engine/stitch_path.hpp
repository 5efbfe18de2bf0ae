// Device paths the benchmarks drive engine::step with: a sample at a point,
// and the stitching path of the embroidery scenes (down through each stencil
// target and back, 0.4 s each, at 1 kHz).
#pragma once

#include <cmath>
#include <vector>

#include "engine/device_io.hpp"
#include "engine/model.hpp"

namespace heritage::bench {

inline engine::DeviceSample device_at(glm::dvec3 p, glm::dvec3 v) {
  engine::DeviceSample d;
  d.position_m = p;
  d.velocity_m_per_s = v;
  return d;
}

inline std::vector<engine::DeviceSample> stitching_path(const engine::Model& m) {
  std::vector<engine::DeviceSample> out;
  glm::dvec3 prev{0.0};
  for (const auto& target : *m.stencil()) {
    for (int i = 0; i < 400; ++i) {
      const glm::dvec3 p = target.position_m + glm::dvec3(0.0, 0.003 - 0.011 * std::sin(M_PI * i / 400.0), 0.0);
      out.push_back(device_at(p, out.empty() ? glm::dvec3(0.0) : (p - prev) / 1e-3));
      prev = p;
    }
  }
  return out;
}

}  // namespace heritage::bench
