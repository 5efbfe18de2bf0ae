// The fabric patch's local displacement field: a pre-tensioned membrane on a
// square grid over the hoop, clamped at the ring. Each tick takes one implicit
// (backward Euler) step of its overdamped dynamics by Gauss-Seidel sweeps,
// which only ever lowers the incremental potential, so the stored energy never
// increases without input, at any dt. The needle pins the node under it while
// it presses (the fabric is where the needle is) and loads it with the shaft
// friction afterwards. The displacement is what the renderer draws.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "engine/scene/scene.hpp"

namespace heritage::engine::physics {

class FabricGrid {
 public:
  static FabricGrid build(const HoopSpec& hoop);

  int nodes_per_side() const { return n_; }
  int node_count() const { return n_ * n_; }
  double spacing_m() const { return spacing_m_; }
  // Scene-frame rest position of node (i, j); i along +x, j along +z.
  glm::dvec3 rest_position_m(int i, int j) const;
  int index(int i, int j) const { return j * n_ + i; }
  bool is_free(int node) const { return free_[static_cast<std::size_t>(node)] != 0; }
  // The free node nearest a fabric-plane point (x, z) relative to the hoop centre, or -1.
  int nearest_free_node(glm::dvec2 plane_m) const;
  double tension_N_per_m() const { return tension_N_per_m_; }
  double node_damping_Ns_per_m() const { return node_damping_Ns_per_m_; }
  int solver_sweeps() const { return sweeps_; }
  // The free nodes of row j are i in [row_begin(j), row_end(j)).
  int row_begin(int j) const { return row_begin_[static_cast<std::size_t>(j)]; }
  int row_end(int j) const { return row_end_[static_cast<std::size_t>(j)]; }
  std::size_t memory_bytes() const;

 private:
  int n_ = 0;
  double spacing_m_ = 0;
  glm::dvec3 center_m_{0.0};
  double tension_N_per_m_ = 0;
  double node_damping_Ns_per_m_ = 0;
  int sweeps_ = 0;
  std::vector<std::uint8_t> free_;  // 1 inside the ring
  std::vector<int> row_begin_, row_end_;
};

struct FabricState {
  std::vector<double> displacement_m;  // [m] +y displacement per node (row-major, j * n + i)
  std::vector<double> previous_m;      // scratch: the field at the start of the step (sweeps > 1)
  int pinned_node = -1;                // node held at pinned_displacement_m, or -1
  double pinned_displacement_m = 0;    // [m]
  int load_node = -1;                  // node carrying load_N, or -1
  double load_N = 0;                   // [N] +y force on load_node
  bool resting = true;                 // flat, unloaded: the step does no work
};

FabricState make_fabric_state(const FabricGrid& grid);

// One implicit step of length dt (any dt > 0 is stable). Never allocates.
void fabric_step(const FabricGrid& grid, FabricState& state, double dt_s);

// Stored membrane energy 1/2 T sum over edges of (w_i - w_j)^2 [J].
double fabric_energy_J(const FabricGrid& grid, const FabricState& state);

}  // namespace heritage::engine::physics
