// engine::Snapshot: the plain copy of the State that other threads read (the
// renderer draws it, the experimenter console shows it). make_snapshot() sizes
// it for a model; write_snapshot() fills it without allocating, so the servo
// thread can publish it through a seqlock or triple buffer.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/model.hpp"
#include "engine/physics/puncture.hpp"
#include "engine/state.hpp"

namespace heritage::engine {

struct Snapshot {
  double time_s = 0;
  std::uint64_t tick = 0;
  glm::dvec3 tool_m{0.0};            // [m] device point
  glm::dvec3 force_N{0.0};           // [N] last command
  double vase_angle_rad = 0;         // [rad] turntable angle
  bool in_contact = false;           // rigid_contact
  glm::dvec3 proxy_m{0.0};           // [m] god-object (= tool when free)
  physics::PuncturePhase puncture_phase = physics::PuncturePhase::approach;
  double needle_depth_m = 0;         // [m]
  int fabric_nodes_per_side = 0;     // 0 without fabric_deformation
  std::vector<float> fabric_displacement_m;  // [m] +y per node, row-major (j * n + i)
  int glaze_width = 0, glaze_height = 0;     // 0 without glaze_deposition
  std::vector<float> glaze_thickness_m;      // [m] row-major (v * width + u)
  int holes = 0;                     // recorded holes
  int stitched = 0;                  // embroidery targets stitched
};

Snapshot make_snapshot(const Model& model);
void write_snapshot(const Model& model, const State& state, Snapshot& snapshot);

}  // namespace heritage::engine
