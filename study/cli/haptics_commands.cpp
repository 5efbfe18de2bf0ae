// Registers the haptics subcommands (issue 4):
//   heritage devices [--libhd PATH]
//   heritage haptics wall --stiffness-N-per-m K --damping-Ns-per-m B --passivity on|off --seconds S [--json]
#include <cmath>
#include <cstdlib>
#include <memory>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/haptics/device_limits.hpp"
#include "engine/haptics/openhaptics_device.hpp"
#include "engine/haptics/usb_probe.hpp"
#include "engine/haptics/wall_experiment.hpp"
#include "study/cli/commands.hpp"

namespace heritage::cli {

namespace {

namespace hx = engine::haptics;

struct DevicesOptions {
  std::string libhd;
};

struct WallOptions {
  double stiffness_N_per_m = std::nan("");
  double damping_Ns_per_m = std::nan("");
  std::string passivity;
  double seconds = std::nan("");
  bool json = false;
};

void print_limits(std::ostream& out, const hx::DeviceLimits& l) {
  out << "    peak force " << l.peak_force_N << " N, continuous " << l.continuous_force_N << " N, nominal max stiffness "
      << l.nominal_max_stiffness_N_per_m << " N/m, nominal max damping " << l.nominal_max_damping_Ns_per_m
      << " N*s/m, workspace radius " << l.workspace_radius_m << " m\n";
}

int run_devices(Context& ctx, const DevicesOptions& opt) {
  std::ostream& out = ctx.out;
  int missing = 0;
  const hx::DeviceLimits touch = hx::touch_limits();
  const hx::WallCheck stock = hx::check_wall(touch, 0.0, 0.0);
  out << "Simulated Touch: present (always available; used by simulated participants and `heritage haptics wall`)\n";
  print_limits(out, touch);
  out << "    largest passive wall stiffness with no virtual damping: " << stock.max_passive_stiffness_N_per_m
      << " N/m at T = " << touch.servo_period_s * 1e3 << " ms\n";

  auto usb = hx::probe_usb();
  if (!usb.ok()) {
    ++missing;
    out << "USB Touch: not checked: " << usb.error().reason << "\n"
        << "    next step: run on the machine the Touch is plugged into, with access to /dev/bus/usb\n";
  } else if (usb->touches.empty()) {
    ++missing;
    out << "USB Touch: none found among " << usb->devices_seen << " USB devices (looked for VID 2988, PID 0302 or 0301)\n"
        << "    next step: plug the Touch in by USB and check that it appears in `lsusb`\n";
  } else {
    for (const auto& t : usb->touches) {
      char id[32];
      std::snprintf(id, sizeof id, "%04x:%04x", t.vendor_id, t.product_id);
      out << "USB Touch: found " << id << " on bus " << t.bus << " address " << t.address;
      if (!t.serial.empty()) out << ", serial " << t.serial;
      out << "\n";
      if (t.permission_denied) out << "    " << hx::permission_advice() << "\n";
      else if (!t.open_error.empty()) out << "    could not open it: " << t.open_error << "\n";
    }
  }
  if (usb.ok())
    out << "USB hotplug: " << (usb->hotplug_supported ? "supported (a disconnect is reported)" : "not supported by this libusb")
        << "\n";

  std::string libhd = opt.libhd;
  if (libhd.empty())
    if (const char* env = std::getenv("HERITAGE_LIBHD")) libhd = env;
  if (libhd.empty()) libhd = "libHD.so";
  const hx::HdRuntimeProbe rt = hx::probe_hd_runtime(libhd);
  if (!rt.found) {
    ++missing;
    out << "OpenHaptics runtime: not found (" << libhd << ": " << rt.detail << ")\n"
        << "    next step: install the 3D Systems OpenHaptics runtime and Touch device driver, "
           "or point --libhd / HERITAGE_LIBHD at libHD.so\n";
  } else {
    out << "OpenHaptics runtime: found at " << rt.path << "\n";
    auto dev = hx::OpenHapticsDevice::open(hx::OpenHapticsOptions{libhd, ""});
    if (!dev.ok()) {
      ++missing;
      out << "    device: not available: " << dev.error().message() << "\n";
    } else {
      out << "    device: initialised; its reported limits:\n";
      print_limits(out, (*dev)->limits());
    }
  }
  if (missing > 0)
    out << "Only the simulated Touch is usable here" << (missing == 3 ? ": no Touch on USB and no OpenHaptics runtime" : "")
        << ". Simulated sessions and `heritage haptics wall` work; a haptic session needs the parts above.\n";
  else
    out << "Everything needed for a haptic session is present.\n";
  return 0;
}

common::Status validate(const WallOptions& o) {
  if (!std::isfinite(o.stiffness_N_per_m) || o.stiffness_N_per_m <= 0.0 || o.stiffness_N_per_m > 1e6)
    return common::bad_input("--stiffness-N-per-m", "", "must be a stiffness in N/m, greater than 0 and at most 1e6");
  if (!std::isfinite(o.damping_Ns_per_m) || std::fabs(o.damping_Ns_per_m) > 100.0)
    return common::bad_input("--damping-Ns-per-m", "", "must be a damping in N*s/m between -100 and 100");
  if (o.passivity != "on" && o.passivity != "off")
    return common::bad_input("--passivity", "", "must be on or off");
  if (!std::isfinite(o.seconds) || o.seconds <= 0.0 || o.seconds > 600.0)
    return common::bad_input("--seconds", "", "must be a duration in seconds, greater than 0 and at most 600");
  return {};
}

nlohmann::json counters_json(const hx::SafetyCounters& c) {
  return {{"watchdog_stale_sample", c.watchdog_stale_sample},
          {"watchdog_tick_gap", c.watchdog_tick_gap},
          {"nonfinite", c.nonfinite},
          {"velocity_limit", c.velocity_limit},
          {"workspace_limit", c.workspace_limit},
          {"force_clamp", c.force_clamp},
          {"startup_hold", c.startup_hold},
          {"ramp", c.ramp},
          {"impulse_limit", c.impulse_limit},
          {"safe_state_entries", c.safe_state_entries}};
}

int run_wall(Context& ctx, const WallOptions& o) {
  if (auto s = validate(o); !s.ok()) return ctx.fail(s.error());
  hx::WallExperimentParams p;
  p.stiffness_N_per_m = o.stiffness_N_per_m;
  p.damping_Ns_per_m = o.damping_Ns_per_m;
  p.passivity = o.passivity == "on";
  p.press_seconds = o.seconds;
  const hx::WallCheck check = hx::check_wall(p.touch.limits, p.stiffness_N_per_m, p.damping_Ns_per_m);
  const hx::WallExperimentResult r = hx::run_wall_experiment(p);
  if (o.json) {
    nlohmann::json j = {
        {"stiffness_N_per_m", p.stiffness_N_per_m},
        {"damping_Ns_per_m", p.damping_Ns_per_m},
        {"passivity", p.passivity},
        {"seconds", p.press_seconds},
        {"simulated_seconds", r.simulated_seconds},
        {"peak_force_N", r.peak_force_N},
        {"max_penetration_m", r.max_penetration_m},
        {"net_energy_generated_J", r.net_energy_generated_J},
        {"sustained_oscillation", r.sustained_oscillation},
        {"oscillation_rms_m", r.oscillation_rms_m},
        {"oscillation_growth_per_s", r.oscillation_growth_per_s},
        {"window_energy_generated_J", r.window_energy_generated_J},
        {"safety", counters_json(r.safety)},
        {"passivity_controller",
         {{"active_ticks", r.passivity.active_ticks},
          {"saturated_ticks", r.passivity.saturated_ticks},
          {"max_alpha_Ns_per_m", r.passivity.max_alpha_Ns_per_m},
          {"min_observed_energy_J", r.passivity.min_energy_J}}},
        {"device_check",
         {{"passive", check.passive},
          {"within_nominal_stiffness", check.within_nominal_stiffness},
          {"within_nominal_damping", check.within_nominal_damping},
          {"required_damping_Ns_per_m", check.required_damping_Ns_per_m},
          {"max_passive_stiffness_N_per_m", check.max_passive_stiffness_N_per_m},
          {"explanation", check.explanation}}},
    };
    ctx.out << j.dump(2) << "\n";
    return 0;
  }
  std::ostream& out = ctx.out;
  out << "Simulated wall: K = " << p.stiffness_N_per_m << " N/m, B = " << p.damping_Ns_per_m << " N*s/m, passivity control "
      << o.passivity << ", " << p.press_seconds << " s press (" << r.simulated_seconds << " s simulated incl. start-up ramp)\n"
      << "Device check: " << check.explanation << "\n"
      << "Peak force: " << r.peak_force_N << " N\n"
      << "Max penetration: " << r.max_penetration_m * 1e3 << " mm\n"
      << "Net energy generated by the wall: " << r.net_energy_generated_J * 1e3 << " mJ"
      << (r.net_energy_generated_J > 1e-4 ? " (active: the wall pumped energy into the hand)" : "") << "\n"
      << "Sustained oscillation: " << (r.sustained_oscillation ? "yes (the wall buzzes)" : "no") << " (RMS "
      << r.oscillation_rms_m * 1e3 << " mm)\n"
      << "Safety interventions (ticks): force clamp " << r.safety.force_clamp << ", impulse limit " << r.safety.impulse_limit
      << ", velocity limit " << r.safety.velocity_limit << ", workspace limit " << r.safety.workspace_limit << ", non-finite "
      << r.safety.nonfinite << ", watchdog " << r.safety.watchdog_stale_sample + r.safety.watchdog_tick_gap
      << ", start-up hold " << r.safety.startup_hold << ", ramp " << r.safety.ramp << "\n";
  if (p.passivity)
    out << "Passivity controller: active " << r.passivity.active_ticks << " ticks, max added damping "
        << r.passivity.max_alpha_Ns_per_m << " N*s/m\n";
  return 0;
}

}  // namespace

void add_haptics_commands(CLI::App& app, Context& ctx) {
  auto devices_opt = std::make_shared<DevicesOptions>();
  CLI::App* devices = app.add_subcommand("devices", "List the haptic devices found and what is missing");
  devices->add_option("--libhd", devices_opt->libhd, "Path of the OpenHaptics libHD.so (default: $HERITAGE_LIBHD, then the loader's search path)");
  devices->callback([&ctx, devices_opt] { ctx.exit_code = run_devices(ctx, *devices_opt); });

  auto wall_opt = std::make_shared<WallOptions>();
  CLI::App* haptics = app.add_subcommand("haptics", "Haptic device experiments");
  haptics->require_subcommand(1);
  CLI::App* wall = haptics->add_subcommand("wall", "Simulate a hand pressing the simulated Touch into a virtual wall");
  wall->add_option("--stiffness-N-per-m", wall_opt->stiffness_N_per_m, "Wall stiffness K [N/m]")->required();
  wall->add_option("--damping-Ns-per-m", wall_opt->damping_Ns_per_m, "Virtual damping B [N*s/m]")->required();
  wall->add_option("--passivity", wall_opt->passivity, "Time-domain passivity control: on or off")->required();
  wall->add_option("--seconds", wall_opt->seconds, "Duration of the press [s]")->required();
  wall->add_flag("--json", wall_opt->json, "Print the result as JSON");
  wall->callback([&ctx, wall_opt] { run_wall(ctx, *wall_opt); });
}

}  // namespace heritage::cli
