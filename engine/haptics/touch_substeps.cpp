#include "engine/haptics/touch_substeps.hpp"

#include <cmath>
#include <cstddef>

#include "common/check.hpp"

namespace heritage::engine::haptics {

SubstepPlan SubstepPlan::build(const SubstepCoefficients& c) {
  CHECK_GE(c.substeps, 1);
  SubstepPlan p;
  p.c_ = c;
  const auto n = static_cast<std::size_t>(c.substeps);
  p.vx_.resize(n);
  p.vv_.resize(n);
  p.vu_.resize(n);
  p.va_.resize(n);
  // The substep recurrence run on coefficient vectors (of x, v, u, a_step).
  double X[4] = {1, 0, 0, 0}, V[4] = {0, 1, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const double U[4] = {0, 0, 1, static_cast<double>(i)};  // u_i = u + i a_step
    for (int k = 0; k < 4; ++k) {
      V[k] = V[k] + (U[k] - c.kv * V[k]) - c.kx_per_s * X[k];
      X[k] = X[k] + c.h_s * V[k];
    }
    p.vx_[i] = V[0];
    p.vv_[i] = V[1];
    p.vu_[i] = V[2];
    p.va_[i] = V[3];
  }
  p.xx_ = X[0];
  p.xv_ = X[1];
  p.xu_ = X[2];
  p.xa_ = X[3];
  return p;
}

SubstepPlan::Axis SubstepPlan::advance(double x, double v, double a0, double a_step) const noexcept {
  const std::size_t n = vx_.size();
  const double f = c_.friction_m_per_s;
  if (v != 0.0) {
    // Sliding one way: the map holds while every substep's velocity keeps the
    // sign (a substep that reaches zero or reverses is the friction rule's case).
    const double s = v > 0.0 ? 1.0 : -1.0;
    const double u = a0 - f * s;
    bool same_way = true;
    double v2 = 0.0, vi = v;
    for (std::size_t i = 0; i < n; ++i) {
      vi = vx_[i] * x + vv_[i] * v + vu_[i] * u + va_[i] * a_step;
      same_way &= vi * s > 0.0;
      v2 += vi * vi;
    }
    if (same_way) return Axis{xx_ * x + xv_ * v + xu_ * u + xa_ * a_step, vi, v2, true};
  } else {
    // Held: the other forces' change a0 + i a_step - kx x is linear in i, so
    // its two ends bound it.
    const double first = a0 - c_.kx_per_s * x;
    const double last = (a0 + a_step * static_cast<double>(n - 1)) - c_.kx_per_s * x;
    if (std::fabs(first) <= f && std::fabs(last) <= f) return Axis{x, 0.0, 0.0, true};
  }
  return advance_stepwise(x, v, a0, a_step);
}

SubstepPlan::Axis SubstepPlan::advance_stepwise(double x, double v, double a0, double a_step) const noexcept {
  const int n = c_.substeps;
  const double f = c_.friction_m_per_s;
  double v2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double dv = ((a0 + a_step * static_cast<double>(i)) - c_.kv * v) - c_.kx_per_s * x;  // the other forces'
    const bool held = std::fabs(dv) <= f;
    const double dir = v != 0.0 ? (v > 0.0 ? 1.0 : -1.0) : (dv > 0.0 ? 1.0 : -1.0);
    const double va = (v - f * dir) + dv;
    const double v_new = held && (v == 0.0 || va * v < 0.0) ? 0.0 : va;
    x += v_new * c_.h_s;  // semi-implicit Euler
    v2 += v_new * v_new;
    v = v_new;
  }
  return Axis{x, v, v2, false};
}

}  // namespace heritage::engine::haptics
