#include "engine/snapshot.hpp"

#include <algorithm>

namespace heritage::engine {

Snapshot make_snapshot(const Model& model) {
  Snapshot s;
  if (const auto* f = model.fabric()) {
    s.fabric_nodes_per_side = f->nodes_per_side();
    s.fabric_displacement_m.assign(static_cast<std::size_t>(f->node_count()), 0.0f);
  }
  if (const auto* g = model.glaze_map()) {
    s.glaze_width = g->width();
    s.glaze_height = g->height();
    s.glaze_thickness_m.assign(static_cast<std::size_t>(g->texel_count()), 0.0f);
  }
  return s;
}

void write_snapshot(const Model& model, const State& state, Snapshot& s) {
  (void)model;
  s.time_s = state.time_s;
  s.tick = state.tick;
  s.tool_m = state.tool_m;
  s.force_N = state.force.force_N;
  s.vase_angle_rad = state.vase_angle_rad;
  s.in_contact = state.contact && state.contact->in_contact;
  s.proxy_m = state.contact ? state.contact->proxy_m : state.tool_m;
  s.puncture_phase = state.puncture ? state.puncture->phase : physics::PuncturePhase::approach;
  s.needle_depth_m = state.puncture ? state.puncture->depth_m : 0.0;
  s.holes = state.puncture ? static_cast<int>(state.puncture->holes.size()) : 0;
  s.stitched = state.embroidery ? static_cast<int>(state.embroidery->errors_m.size()) : 0;
  if (state.fabric) {
    CHECK_EQ(s.fabric_displacement_m.size(), state.fabric->displacement_m.size());
    std::copy(state.fabric->displacement_m.begin(), state.fabric->displacement_m.end(), s.fabric_displacement_m.begin());
  }
  if (state.glaze) {
    CHECK_EQ(s.glaze_thickness_m.size(), state.glaze->thickness_m.size());
    std::copy(state.glaze->thickness_m.begin(), state.glaze->thickness_m.end(), s.glaze_thickness_m.begin());
  }
}

}  // namespace heritage::engine
