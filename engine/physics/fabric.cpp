#include "engine/physics/fabric.hpp"

#include <algorithm>
#include <cmath>

namespace heritage::engine::physics {

FabricGrid FabricGrid::build(const HoopSpec& hoop) {
  FabricGrid g;
  g.n_ = hoop.fabric.grid_nodes;
  g.spacing_m_ = 2.0 * hoop.radius_m / (g.n_ - 1);
  g.center_m_ = hoop.center_m;
  g.tension_N_per_m_ = hoop.fabric.tension_N_per_m;
  g.node_damping_Ns_per_m_ = hoop.fabric.damping_Ns_per_m3 * g.spacing_m_ * g.spacing_m_;
  g.sweeps_ = hoop.fabric.solver_sweeps;
  g.free_.assign(static_cast<std::size_t>(g.n_ * g.n_), 0);
  g.row_begin_.assign(static_cast<std::size_t>(g.n_), 0);
  g.row_end_.assign(static_cast<std::size_t>(g.n_), 0);
  for (int j = 1; j + 1 < g.n_; ++j) {
    int begin = -1, end = -1;
    for (int i = 1; i + 1 < g.n_; ++i) {
      const double x = -hoop.radius_m + i * g.spacing_m_, z = -hoop.radius_m + j * g.spacing_m_;
      if (std::hypot(x, z) < hoop.radius_m * (1.0 - 1e-9)) {
        g.free_[static_cast<std::size_t>(g.index(i, j))] = 1;
        if (begin < 0) begin = i;
        end = i + 1;
      }
    }
    // Inside a circle the free nodes of a row are contiguous.
    if (begin >= 0) {
      g.row_begin_[static_cast<std::size_t>(j)] = begin;
      g.row_end_[static_cast<std::size_t>(j)] = end;
    }
  }
  return g;
}

glm::dvec3 FabricGrid::rest_position_m(int i, int j) const {
  const double r = 0.5 * spacing_m_ * (n_ - 1);
  return {center_m_.x - r + i * spacing_m_, center_m_.y, center_m_.z - r + j * spacing_m_};
}

int FabricGrid::nearest_free_node(glm::dvec2 plane_m) const {
  const double r = 0.5 * spacing_m_ * (n_ - 1);
  const int i = static_cast<int>(std::lround((plane_m.x + r) / spacing_m_));
  const int j = static_cast<int>(std::lround((plane_m.y + r) / spacing_m_));
  if (i < 0 || j < 0 || i >= n_ || j >= n_) return -1;
  const int k = index(i, j);
  return is_free(k) ? k : -1;
}

std::size_t FabricGrid::memory_bytes() const {
  return sizeof(*this) + free_.capacity() + (row_begin_.capacity() + row_end_.capacity()) * sizeof(int);
}

FabricState make_fabric_state(const FabricGrid& grid) {
  FabricState s;
  s.displacement_m.assign(static_cast<std::size_t>(grid.node_count()), 0.0);
  s.previous_m.assign(static_cast<std::size_t>(grid.node_count()), 0.0);
  return s;
}

void fabric_step(const FabricGrid& grid, FabricState& s, double dt_s) {
  if (s.resting && s.pinned_node < 0 && s.load_node < 0) return;
  const int n = grid.nodes_per_side();
  const double T = grid.tension_N_per_m();
  const double a = grid.node_damping_Ns_per_m() / dt_s;
  const double inv = 1.0 / (a + 4.0 * T);
  const int sweeps = grid.solver_sweeps();
  double* w = s.displacement_m.data();
  // With one sweep, each node still holds its start-of-step value when it is
  // updated, so the field itself serves as w0 and no copy is needed.
  const double* w0 = w;
  if (sweeps > 1) {
    std::copy(s.displacement_m.begin(), s.displacement_m.end(), s.previous_m.begin());
    w0 = s.previous_m.data();
  }
  if (s.pinned_node >= 0) w[s.pinned_node] = s.pinned_displacement_m;
  // Backward Euler of the overdamped membrane, c dw/dt = T lap(w) + f: each
  // Gauss-Seidel update minimises a/2 |w - w0|^2 + E(w) - f.w in one node, so
  // the energy after the step never exceeds the energy before it (f = 0).
  const bool driven = s.pinned_node >= 0 || s.load_node >= 0;
  double max_abs = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (int j = 1; j + 1 < n; ++j) {
      const int begin = grid.row_begin(j), end = grid.row_end(j);
      for (int k = j * n + begin; k < j * n + end; ++k) {
        if (k == s.pinned_node) continue;
        const double f = k == s.load_node ? s.load_N : 0.0;
        w[k] = (a * w0[k] + T * (w[k - 1] + w[k + 1] + w[k - n] + w[k + n]) + f) * inv;
      }
    }
  }
  if (!driven) {
    for (int k = 0; k < n * n; ++k) max_abs = std::max(max_abs, std::fabs(w[k]));
    if (max_abs < 1e-9) {
      std::fill(s.displacement_m.begin(), s.displacement_m.end(), 0.0);
      s.resting = true;
      return;
    }
  }
  s.resting = false;
}

double fabric_energy_J(const FabricGrid& grid, const FabricState& s) {
  const int n = grid.nodes_per_side();
  double e = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int k = j * n + i;
      const double wk = grid.is_free(k) ? s.displacement_m[static_cast<std::size_t>(k)] : 0.0;
      if (i + 1 < n) {
        const double wr = grid.is_free(k + 1) ? s.displacement_m[static_cast<std::size_t>(k + 1)] : 0.0;
        e += (wk - wr) * (wk - wr);
      }
      if (j + 1 < n) {
        const double wu = grid.is_free(k + n) ? s.displacement_m[static_cast<std::size_t>(k + n)] : 0.0;
        e += (wk - wu) * (wk - wu);
      }
    }
  }
  return 0.5 * grid.tension_N_per_m() * e;
}

}  // namespace heritage::engine::physics
