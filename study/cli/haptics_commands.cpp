// Registers the haptics subcommands (issue 4):
//   heritage devices [--libhd PATH] [--json]
//   heritage haptics wall --stiffness-N-per-m K --damping-Ns-per-m B --passivity on|off --seconds S
//                         [--tremor-rms-mm A] [--tremor-Hz F] [--transport-delay-ticks N] [--json]
//
// `heritage devices --json` prints one object whose shape is stable (every
// key is always present; null where it does not apply). Version 1:
//   schema                       "heritage.devices/1"
//   simulated_touch              {available: true, limits: LIMITS, max_passive_stiffness_N_per_m}
//   usb                          {checked: bool, error: string|null (why USB could not be enumerated),
//                                 devices_seen: int|null, hotplug_supported: bool|null,
//                                 touches: [{bus, address, vendor_id: "2988", product_id: "0302",
//                                            serial: string|null,
//                                            access: "ok"|"permission_denied"|"open_failed",
//                                            open_error: string|null (libusb error name),
//                                            udev_rule: string|null (when permission_denied)}],
//                                 next_step: string|null}
//   openhaptics                  {library: the name or path tried, found: bool, path: string|null,
//                                 reason: string|null (dlerror or the missing entry point),
//                                 device: null (runtime not found) |
//                                         {initialised: bool, error: string|null, limits: LIMITS|null},
//                                 next_step: string|null}
//   haptic_session_ready         bool: a Touch is reachable through OpenHaptics
//   missing                      [strings from "usb_touch", "usb_access", "openhaptics_runtime",
//                                 "openhaptics_device"]
// LIMITS is {name, peak_force_N, continuous_force_N, nominal_max_stiffness_N_per_m,
// nominal_max_damping_Ns_per_m, workspace_radius_m, max_velocity_m_per_s,
// device_damping_Ns_per_m, servo_period_s, transport_delay_s}. The command
// exits 0 whatever is missing; a new key may be added, none is removed or
// changes meaning without a new schema version.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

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
  bool json = false;
};

struct WallOptions {
  double stiffness_N_per_m = std::nan("");
  double damping_Ns_per_m = std::nan("");
  std::string passivity;
  double seconds = std::nan("");
  double tremor_rms_mm = 0.1;
  double tremor_Hz = 9.5;
  int transport_delay_ticks = hx::kTouchTransportDelayTicks;
  bool json = false;
};

// What `heritage devices` found, gathered once and printed as text or JSON.
struct DeviceSurvey {
  hx::DeviceLimits simulated = hx::kSimulatedTouchLimits;
  double simulated_max_passive_N_per_m = 0.0;
  common::Result<hx::UsbProbeReport> usb = common::failure("", "", "not probed");
  std::string libhd;
  hx::HdRuntimeProbe runtime;
  bool device_tried = false;
  bool device_ok = false;
  std::string device_error;
  std::optional<hx::DeviceLimits> device_limits;

  bool usb_touch_found() const { return usb.ok() && !usb->touches.empty(); }
  bool usb_access_denied() const {
    if (!usb.ok()) return false;
    for (const auto& t : usb->touches)
      if (t.permission_denied) return true;
    return false;
  }
  std::vector<std::string> missing() const {
    std::vector<std::string> m;
    if (!usb_touch_found()) m.push_back("usb_touch");
    if (usb_access_denied()) m.push_back("usb_access");
    if (!runtime.found) m.push_back("openhaptics_runtime");
    else if (!device_ok) m.push_back("openhaptics_device");
    return m;
  }
};

const char* kUsbUnavailableNextStep = "run on the machine the Touch is plugged into, with access to /dev/bus/usb";
const char* kNoUsbTouchNextStep = "plug the Touch in by USB and check that it appears in `lsusb`";
const char* kNoRuntimeNextStep =
    "install the 3D Systems OpenHaptics runtime and Touch device driver, or point --libhd / HERITAGE_LIBHD at libHD.so";

DeviceSurvey survey_devices(const DevicesOptions& opt) {
  DeviceSurvey s;
  s.simulated_max_passive_N_per_m = hx::check_wall(s.simulated, 0.0, 0.0).max_passive_stiffness_N_per_m;
  s.usb = hx::probe_usb();
  s.libhd = opt.libhd;
  if (s.libhd.empty())
    if (const char* env = std::getenv("HERITAGE_LIBHD")) s.libhd = env;
  if (s.libhd.empty()) s.libhd = "libHD.so";
  s.runtime = hx::probe_hd_runtime(s.libhd);
  if (s.runtime.found) {
    s.device_tried = true;
    auto dev = hx::OpenHapticsDevice::open(hx::OpenHapticsOptions{s.libhd, ""});
    if (dev.ok()) {
      s.device_ok = true;
      s.device_limits = (*dev)->limits();
    } else {
      s.device_error = dev.error().message();
    }
  }
  return s;
}

std::string usb_id(std::uint16_t id) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04x", id);
  return buf;
}

nlohmann::json limits_json(const hx::DeviceLimits& l) {
  return {{"name", std::string(l.name)},
          {"peak_force_N", l.peak_force_N},
          {"continuous_force_N", l.continuous_force_N},
          {"nominal_max_stiffness_N_per_m", l.nominal_max_stiffness_N_per_m},
          {"nominal_max_damping_Ns_per_m", l.nominal_max_damping_Ns_per_m},
          {"workspace_radius_m", l.workspace_radius_m},
          {"max_velocity_m_per_s", l.max_velocity_m_per_s},
          {"device_damping_Ns_per_m", l.device_damping_Ns_per_m},
          {"servo_period_s", l.servo_period_s},
          {"transport_delay_s", l.transport_delay_s}};
}

nlohmann::json or_null(const std::string& s) { return s.empty() ? nlohmann::json(nullptr) : nlohmann::json(s); }

nlohmann::json devices_json(const DeviceSurvey& s) {
  nlohmann::json usb = {{"checked", s.usb.ok()},
                        {"error", s.usb.ok() ? nlohmann::json(nullptr) : nlohmann::json(s.usb.error().reason)},
                        {"devices_seen", nullptr},
                        {"hotplug_supported", nullptr},
                        {"touches", nlohmann::json::array()},
                        {"next_step", nullptr}};
  if (s.usb.ok()) {
    usb["devices_seen"] = s.usb->devices_seen;
    usb["hotplug_supported"] = s.usb->hotplug_supported;
    for (const auto& t : s.usb->touches) {
      const char* access = t.permission_denied ? "permission_denied" : (t.open_error.empty() ? "ok" : "open_failed");
      usb["touches"].push_back({{"bus", t.bus},
                                {"address", t.address},
                                {"vendor_id", usb_id(t.vendor_id)},
                                {"product_id", usb_id(t.product_id)},
                                {"serial", or_null(t.serial)},
                                {"access", access},
                                {"open_error", or_null(t.open_error)},
                                {"udev_rule", t.permission_denied ? nlohmann::json(hx::touch_udev_rule()) : nlohmann::json(nullptr)}});
    }
    if (s.usb->touches.empty()) usb["next_step"] = kNoUsbTouchNextStep;
    else if (s.usb_access_denied()) usb["next_step"] = hx::permission_advice();
  } else {
    usb["next_step"] = kUsbUnavailableNextStep;
  }
  nlohmann::json device = nullptr;
  if (s.device_tried)
    device = {{"initialised", s.device_ok},
              {"error", or_null(s.device_error)},
              {"limits", s.device_limits ? limits_json(*s.device_limits) : nlohmann::json(nullptr)}};
  nlohmann::json oh = {{"library", s.libhd},
                       {"found", s.runtime.found},
                       {"path", or_null(s.runtime.path)},
                       {"reason", s.runtime.found ? nlohmann::json(nullptr) : nlohmann::json(s.runtime.detail)},
                       {"device", device},
                       {"next_step", s.runtime.found ? (s.device_ok ? nlohmann::json(nullptr) : nlohmann::json(s.device_error))
                                                     : nlohmann::json(kNoRuntimeNextStep)}};
  return {{"schema", "heritage.devices/1"},
          {"simulated_touch",
           {{"available", true},
            {"limits", limits_json(s.simulated)},
            {"max_passive_stiffness_N_per_m", s.simulated_max_passive_N_per_m}}},
          {"usb", usb},
          {"openhaptics", oh},
          {"haptic_session_ready", s.device_ok},
          {"missing", s.missing()}};
}

void print_limits(std::ostream& out, const hx::DeviceLimits& l) {
  out << "    peak force " << l.peak_force_N << " N, continuous " << l.continuous_force_N << " N, nominal max stiffness "
      << l.nominal_max_stiffness_N_per_m << " N/m, nominal max damping " << l.nominal_max_damping_Ns_per_m
      << " N*s/m, workspace radius " << l.workspace_radius_m << " m\n";
}

void print_devices(std::ostream& out, const DeviceSurvey& s) {
  out << "Simulated Touch: present (always available; used by simulated participants and `heritage haptics wall`)\n";
  print_limits(out, s.simulated);
  out << "    largest passive wall stiffness with no virtual damping: " << s.simulated_max_passive_N_per_m << " N/m at T = "
      << s.simulated.servo_period_s * 1e3 << " ms and " << s.simulated.transport_delay_s * 1e3 << " ms transport delay\n";
  if (!s.usb.ok()) {
    out << "USB Touch: not checked: " << s.usb.error().reason << "\n    next step: " << kUsbUnavailableNextStep << "\n";
  } else if (s.usb->touches.empty()) {
    out << "USB Touch: none found among " << s.usb->devices_seen << " USB devices (looked for VID 2988, PID 0302 or 0301)\n"
        << "    next step: " << kNoUsbTouchNextStep << "\n";
  } else {
    for (const auto& t : s.usb->touches) {
      out << "USB Touch: found " << usb_id(t.vendor_id) << ":" << usb_id(t.product_id) << " on bus " << t.bus << " address "
          << t.address;
      if (!t.serial.empty()) out << ", serial " << t.serial;
      out << "\n";
      if (t.permission_denied) out << "    " << hx::permission_advice() << "\n";
      else if (!t.open_error.empty()) out << "    could not open it: " << t.open_error << "\n";
    }
  }
  if (s.usb.ok())
    out << "USB hotplug: " << (s.usb->hotplug_supported ? "supported (a disconnect is reported)" : "not supported by this libusb")
        << "\n";
  if (!s.runtime.found) {
    out << "OpenHaptics runtime: not found (" << s.libhd << ": " << s.runtime.detail << ")\n"
        << "    next step: " << kNoRuntimeNextStep << "\n";
  } else {
    out << "OpenHaptics runtime: found at " << s.runtime.path << "\n";
    if (!s.device_ok) {
      out << "    device: not available: " << s.device_error << "\n";
    } else {
      out << "    device: initialised; its reported limits:\n";
      print_limits(out, *s.device_limits);
    }
  }
  const auto missing = s.missing();
  if (!missing.empty())
    out << "Only the simulated Touch is usable here"
        << (!s.usb_touch_found() && !s.runtime.found ? ": no Touch on USB and no OpenHaptics runtime" : "")
        << ". Simulated sessions and `heritage haptics wall` work; a haptic session needs the parts above.\n";
  else
    out << "Everything needed for a haptic session is present.\n";
}

int run_devices(Context& ctx, const DevicesOptions& opt) {
  const DeviceSurvey s = survey_devices(opt);
  if (opt.json) ctx.out << devices_json(s).dump(2) << "\n";
  else print_devices(ctx.out, s);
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
  if (!std::isfinite(o.tremor_rms_mm) || o.tremor_rms_mm < 0.0 || o.tremor_rms_mm > 5.0)
    return common::bad_input("--tremor-rms-mm", "", "must be an RMS amplitude in mm between 0 (no tremor) and 5");
  if (!std::isfinite(o.tremor_Hz) || o.tremor_Hz < 1.0 || o.tremor_Hz > 30.0)
    return common::bad_input("--tremor-Hz", "", "must be a frequency in Hz between 1 and 30 (physiological tremor is 8-12 Hz)");
  if (o.transport_delay_ticks < 0 || o.transport_delay_ticks > hx::SimulatedTouch::kMaxDelay)
    return common::bad_input("--transport-delay-ticks", "", "must be a whole number of servo periods between 0 and 7");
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
  p.tremor.rms_m = o.tremor_rms_mm * 1e-3;
  p.tremor.frequency_Hz = o.tremor_Hz;
  p.touch = hx::SimulatedTouchParams::with_transport_delay(o.transport_delay_ticks);
  const hx::WallCheck check = hx::check_wall(p.touch.limits, p.stiffness_N_per_m, p.damping_Ns_per_m);
  const hx::WallExperimentResult r = hx::run_wall_experiment(p);
  if (o.json) {
    nlohmann::json j = {
        {"stiffness_N_per_m", p.stiffness_N_per_m},
        {"damping_Ns_per_m", p.damping_Ns_per_m},
        {"passivity", p.passivity},
        {"seconds", p.press_seconds},
        {"tremor_rms_m", p.tremor.rms_m},
        {"tremor_frequency_Hz", p.tremor.frequency_Hz},
        {"transport_delay_ticks", p.touch.transport_delay_ticks},
        {"device_damping_Ns_per_m", p.touch.damping_Ns_per_m},
        {"simulated_seconds", r.simulated_seconds},
        {"peak_force_N", r.peak_force_N},
        {"max_penetration_m", r.max_penetration_m},
        {"net_energy_generated_J", r.net_energy_generated_J},
        {"port_energy_generated_J", r.port_energy_generated_J},
        {"sustained_oscillation", r.sustained_oscillation},
        {"oscillation_rms_m", r.oscillation_rms_m},
        {"oscillation_growth_per_s", r.oscillation_growth_per_s},
        {"window_energy_generated_J", r.window_energy_generated_J},
        {"window_port_energy_generated_J", r.window_port_energy_generated_J},
        {"tremor_response_rms_m", r.tremor_response_rms_m},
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
      << "Hand: tremor " << o.tremor_rms_mm << " mm RMS at " << o.tremor_Hz << " Hz; transport delay " << o.transport_delay_ticks
      << " ticks (device damping " << p.touch.damping_Ns_per_m << " N*s/m)\n"
      << "Device check: " << check.explanation << "\n"
      << "Peak force: " << r.peak_force_N << " N\n"
      << "Max penetration: " << r.max_penetration_m * 1e3 << " mm\n"
      << "Net energy generated by the wall: " << r.net_energy_generated_J * 1e3 << " mJ"
      << (r.net_energy_generated_J > 1e-4 ? " (active: the wall pumped energy into the hand)" : "") << "\n"
      << "Net energy from the device port (wall + mechanism damping): " << r.port_energy_generated_J * 1e3 << " mJ; in the "
      << "last half of the hold " << r.window_port_energy_generated_J * 1e3 << " mJ\n"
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
  devices->add_flag("--json", devices_opt->json,
                    "Print one JSON object (schema heritage.devices/1: simulated_touch, usb, openhaptics, "
                    "haptic_session_ready, missing; see study/cli/haptics_commands.cpp)");
  devices->callback([&ctx, devices_opt] { ctx.exit_code = run_devices(ctx, *devices_opt); });

  auto wall_opt = std::make_shared<WallOptions>();
  CLI::App* haptics = app.add_subcommand("haptics", "Haptic device experiments");
  haptics->require_subcommand(1);
  CLI::App* wall = haptics->add_subcommand("wall", "Simulate a hand pressing the simulated Touch into a virtual wall");
  wall->add_option("--stiffness-N-per-m", wall_opt->stiffness_N_per_m, "Wall stiffness K [N/m]")->required();
  wall->add_option("--damping-Ns-per-m", wall_opt->damping_Ns_per_m, "Virtual damping B [N*s/m]")->required();
  wall->add_option("--passivity", wall_opt->passivity, "Time-domain passivity control: on or off")->required();
  wall->add_option("--seconds", wall_opt->seconds, "Duration of the press [s]")->required();
  wall->add_option("--tremor-rms-mm", wall_opt->tremor_rms_mm,
                   "The hand's physiological tremor along the wall normal, RMS [mm] (default 0.1; 0: none)");
  wall->add_option("--tremor-Hz", wall_opt->tremor_Hz, "Tremor frequency [Hz] (default 9.5; physiological 8-12)");
  wall->add_option("--transport-delay-ticks", wall_opt->transport_delay_ticks,
                   "Servo periods of transport delay in the simulated Touch (default 1; its damping is recalibrated for it)");
  wall->add_flag("--json", wall_opt->json, "Print the result as JSON");
  wall->callback([&ctx, wall_opt] { run_wall(ctx, *wall_opt); });
}

}  // namespace heritage::cli
