// The simulated Touch's substeps along one axis. Within a servo period the
// tip obeys m x'' = F + k (target(t) - x) + c (target' - v) - b v - Coulomb,
// integrated by n semi-implicit Euler substeps of h = T / n. With every force
// pre-scaled by h / m, substep i is
//   v' = v + (a0 + i a_step) - kv v - kx x - f dir,   x' = x + h v'
// where a0 and a_step carry the motor force and the hand's pull toward its
// moving target, kx the grip spring, kv the damping (the mechanism's and the
// grip's) and f the Coulomb friction, which holds a stuck axis while the
// other forces are below it and never reverses the motion it brakes.
//
// While an axis slides one way through the whole period (or stays held), the
// n substeps are one linear map of (x, v, a0 - f dir, a_step), tabulated once
// per plant: advance() applies it and checks every substep's velocity against
// the friction rule, falling back to the substep loop (advance_stepwise())
// when the axis stops, reverses or starts in the period. Both give the same
// scheme; they differ by rounding only.
#pragma once

#include <vector>

namespace heritage::engine::haptics {

struct SubstepCoefficients {
  int substeps = 1;
  double h_s = 0.0;              // [s] one substep
  double kx_per_s = 0.0;         // [1/s] grip stiffness times h / m
  double kv = 0.0;               // [-] damping (mechanism + grip) times h / m
  double friction_m_per_s = 0.0; // [m/s] Coulomb friction times h / m
};

class SubstepPlan {
 public:
  // Tabulates the linear map (allocates: build it with the plant, not in a tick).
  static SubstepPlan build(const SubstepCoefficients& c);

  struct Axis {
    double x_m = 0.0;
    double v_m_per_s = 0.0;
    double v2_sum = 0.0;       // [m^2/s^2] sum of the substeps' squared velocities (for the damping loss)
    bool closed_form = false;  // whether the linear map served (false: the substep loop)
  };
  // a0 [m/s]: the velocity change of the forces other than spring, damping and
  // friction over the first substep; a_step [m/s]: its change per substep.
  Axis advance(double x_m, double v_m_per_s, double a0, double a_step) const noexcept;
  Axis advance_stepwise(double x_m, double v_m_per_s, double a0, double a_step) const noexcept;

  const SubstepCoefficients& coefficients() const noexcept { return c_; }

 private:
  SubstepCoefficients c_;
  // Substep i's velocity (i = 1..n, at index i - 1) and the last position, as
  // coefficients of x, v, u = a0 - f dir and a_step.
  std::vector<double> vx_, vv_, vu_, va_;
  double xx_ = 1.0, xv_ = 0.0, xu_ = 0.0, xa_ = 0.0;
};

}  // namespace heritage::engine::haptics
