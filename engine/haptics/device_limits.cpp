#include "engine/haptics/device_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace heritage::engine::haptics {

WallCheck check_wall(const DeviceLimits& device, double stiffness_N_per_m, double damping_Ns_per_m) {
  WallCheck c;
  c.stiffness_N_per_m = stiffness_N_per_m;
  c.damping_Ns_per_m = damping_Ns_per_m;
  const double lag_s = device.servo_period_s / 2.0 + device.transport_delay_s;
  c.required_damping_Ns_per_m = stiffness_N_per_m * lag_s + std::fabs(damping_Ns_per_m);
  c.max_passive_stiffness_N_per_m = std::max(0.0, (device.device_damping_Ns_per_m - std::fabs(damping_Ns_per_m)) / lag_s);
  c.passive = device.device_damping_Ns_per_m > c.required_damping_Ns_per_m;
  c.within_nominal_stiffness = stiffness_N_per_m <= device.nominal_max_stiffness_N_per_m;
  c.within_nominal_damping = std::fabs(damping_Ns_per_m) <= device.nominal_max_damping_Ns_per_m;
  const char* condition = device.transport_delay_s > 0.0 ? "K(T/2 + T_d) + |B|" : "KT/2 + |B|";
  char buf[512];
  if (c.ok()) {
    std::snprintf(buf, sizeof buf,
                  "K = %.0f N/m and B = %.3g N*s/m are within the %s's limits (b = %.3g > %s = %.3g N*s/m)",
                  stiffness_N_per_m, damping_Ns_per_m, std::string(device.name).c_str(),
                  device.device_damping_Ns_per_m, condition, c.required_damping_Ns_per_m);
  } else if (!c.within_nominal_stiffness || !c.passive) {
    std::snprintf(buf, sizeof buf,
                  "K = %.0f N/m exceeds the %s's stable range (nominal max %.0f N/m; passivity needs b = %.3g > %s = %.3g N*s/m), "
                  "so the wall would buzz without passivity control",
                  stiffness_N_per_m, std::string(device.name).c_str(), device.nominal_max_stiffness_N_per_m,
                  device.device_damping_Ns_per_m, condition, c.required_damping_Ns_per_m);
  } else {
    std::snprintf(buf, sizeof buf, "B = %.3g N*s/m exceeds the %s's nominal max damping %.3g N*s/m", damping_Ns_per_m,
                  std::string(device.name).c_str(), device.nominal_max_damping_Ns_per_m);
  }
  c.explanation = buf;
  return c;
}

}  // namespace heritage::engine::haptics
