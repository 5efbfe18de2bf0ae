#include "study/participants/trial_runner.hpp"

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>

#include "engine/haptics/mouse_mapping.hpp"
#include "engine/haptics/passivity.hpp"
#include "engine/haptics/servo_loop.hpp"
#include "engine/haptics/simulated_touch.hpp"
#include "engine/step.hpp"
#include "study/session/trial_metrics.hpp"

namespace heritage::study::participants {

namespace {

using engine::haptics::MouseMapping;
using glm::dvec2;
using glm::dvec3;

double gauss(Rng& rng, double sd) {
  if (sd <= 0) return 0.0;
  boost::random::normal_distribution<double> n(0.0, sd);
  return n(rng);
}

// An Ornstein-Uhlenbeck error: stationary SD `sd`, correlation time `tau_s`.
// The step is at the servo period, so its decay and noise SD are computed
// once per dt, not per tick.
struct OuNoise {
  double sd = 0, tau_s = 0.6, value = 0;
  void step(Rng& rng, double dt_s) {
    if (dt_s != cached_dt_s_) {
      cached_dt_s_ = dt_s;
      decay_ = std::exp(-dt_s / tau_s);
      step_sd_ = sd * std::sqrt(1.0 - decay_ * decay_);
    }
    value = decay_ * value + gauss(rng, step_sd_);
  }

 private:
  double cached_dt_s_ = -1, decay_ = 0, step_sd_ = 0;
};

struct Observation {
  double t_s = 0;
  dvec3 tool_m{0.0};
  double felt_force_N = 0;  // magnitude at the stylus (0 in the visual arm)
  const engine::State* state = nullptr;
};

struct Command {
  dvec3 hand_m{0.0};
  dvec3 hand_velocity_m_per_s{0.0};
  std::uint32_t buttons = 0;
};

// ---- Embroidery: aim, move, push through, withdraw, for each stencil target.
class EmbroideryController {
 public:
  EmbroideryController(const engine::Model& model, const ArmConditions& arm, const Traits& traits, Rng& rng)
      : model_(model), arm_(arm), t_(traits), tremor_(traits.tremor), streams_seed_(rng()) {
    const auto& hoop = *model.scene().hoop;
    plane_y_m_ = hoop.center_m.y;
    center_m_ = hoop.center_m;
    tolerance_m_ = model.scene().embroidery->tolerance_m;
  }

  dvec3 start_position() const { return center_m_ + dvec3(0.0, kHover_m + 0.01, -0.02); }

  Command update(const Observation& o, double dt_s, Experience& exp) {
    const auto& stencil = *model_.stencil();
    const auto& emb = *o.state->embroidery;
    if (!started_) {
      hand_m_ = o.tool_m;
      started_ = true;
      begin_aim(o, 0);
    }
    switch (phase_) {
      case Phase::aim:
        if (o.t_s >= phase_end_s_) begin_move(o);
        break;
      case Phase::move:
        hand_m_ = move_.position_m(o.t_s - phase_start_s_);
        velocity_ = move_.velocity_m_per_s(o.t_s - phase_start_s_);
        if (o.t_s >= phase_end_s_) begin_descend(o);
        break;
      case Phase::descend: descend(o, dt_s, exp); break;
      case Phase::withdraw:
        hand_m_ = move_.position_m(o.t_s - phase_start_s_);
        velocity_ = move_.velocity_m_per_s(o.t_s - phase_start_s_);
        if (o.t_s >= phase_end_s_) after_withdraw(o, exp, stencil.size(), emb.next_target);
        break;
      case Phase::idle: velocity_ = dvec3(0.0); break;
    }
    Command c;
    c.hand_m = hand_m_ + tremor_.offset_m(o.t_s, dt_s);
    c.hand_velocity_m_per_s = velocity_;
    return c;
  }

 private:
  enum class Phase { aim, move, descend, withdraw, idle };
  static constexpr double kHover_m = 5e-3;            // [m] above the fabric between stitches
  static constexpr double kMaxDepth_m = 9e-3;          // [m] nobody pushes deeper than this
  static constexpr double kVisualDepthGoal_m = 3.5e-3; // [m] "clearly through" for a viewer
  static constexpr double kCheckThreshold_m = 0.45e-3; // [m] lateral uncertainty at which half the aims are checked
  static constexpr double kCheckSlope_m = 0.1e-3;      // [m] logistic width of that choice
  static constexpr double kViewFactor = 0.7;           // depth error projected on the fabric (45 deg view)
  static constexpr double kDropPersistence_s = 0.02;    // a felt drop must last this long to be a pop
  static constexpr double kForceSenseTau_s = 0.03;      // time constant of the felt force (low-pass)

  double depth_sd() const {
    return arm_.stereo ? t_.perception.depth_sd_stereo_m : t_.perception.depth_sd_mono_m;
  }
  // Force perception: with it off (the ablation) the stylus still pushes
  // back on the hand, but the participant senses neither the contact nor the pop.
  bool feels_force() const { return arm_.haptics && t_.haptic_detection; }
  bool feels_contact(double felt_N) const { return feels_force() && felt_N > t_.perception.min_detectable_force_N; }

  // Whether an uncertainty (SD, m) prompts a camera check: a logistic choice
  // around the threshold, so checking grows smoothly with uncertainty.
  bool wants_check(double uncertainty_m) {
    const double z = (uncertainty_m * t_.check_propensity - kCheckThreshold_m) / kCheckSlope_m;
    boost::random::uniform_01<double> u;
    return u(rng_) < 1.0 / (1.0 + std::exp(-z));
  }

  void begin_aim(const Observation& o, int target) {
    rng_.seed(stream_seed(kStitchStream, static_cast<std::uint64_t>(target)));
    target_ = target;
    phase_ = Phase::aim;
    phase_start_s_ = o.t_s;
    double lateral_sd = depth_sd() * kViewFactor;
    double duration = (t_.perception.visual_reaction_time_s + t_.stitch_dwell_s) * t_.pace_factor;
    // Unsure where the point is in depth, a viewer rotates the camera to look again.
    if (wants_check(lateral_sd)) {
      duration += t_.camera_check_time_s * t_.pace_factor;
      lateral_sd /= std::sqrt(2.0);
      ++pending_checks_;
    }
    const auto& tgt = (*model_.stencil())[static_cast<size_t>(std::min<int>(target, static_cast<int>(model_.stencil()->size()) - 1))];
    aim_plane_m_ = tgt.plane_m + dvec2(gauss(rng_, lateral_sd), gauss(rng_, lateral_sd));
    phase_end_s_ = o.t_s + duration;
  }

  void begin_move(const Observation& o) {
    const dvec3 to = center_m_ + dvec3(aim_plane_m_.x, kHover_m, aim_plane_m_.y);
    const double distance = glm::length(to - hand_m_);
    double mt = t_.fitts.movement_time_s(distance, 2.0 * tolerance_m_) * t_.pace_factor;
    mt = std::max(mt, 0.1);
    const double sd = t_.endpoint.sd_m(distance, mt);
    const dvec3 end = to + dvec3(gauss(rng_, sd), 0.0, gauss(rng_, sd));
    move_ = MinimumJerk{hand_m_, end, mt};
    phase_ = Phase::move;
    phase_start_s_ = o.t_s;
    phase_end_s_ = o.t_s + mt;
  }

  void begin_descend(const Observation& o) {
    phase_ = Phase::descend;
    phase_start_s_ = o.t_s;
    peak_force_N_ = 0;
    felt_filtered_N_ = 0;
    drop_time_s_ = 0;
    withdraw_at_s_.reset();
    depth_bias_m_ = gauss(rng_, depth_sd());
    drift_rng_.seed(stream_seed(kDriftStream, ++pushes_));
    stitched_before_ = o.state->embroidery->next_target;
  }

  void descend(const Observation& o, double dt_s, Experience& exp) {
    // A stylus pushes at the hand's speed; the mouse arm sets depth with the wheel, notch by notch.
    const double v = (arm_.haptics ? t_.push_speed_m_per_s : t_.wheel_notch_rate_per_s * MouseMapping::kWheelStep_m) /
                     t_.pace_factor;
    hand_m_.y -= v * dt_s;
    velocity_ = dvec3(0.0, -v, 0.0);
    // Lateral drift of the hand. A felt force on the needle anchors it: the
    // hand braces against a contact it senses (a numb hand cannot).
    const bool anchored = feels_contact(o.felt_force_N);
    const double drift = t_.lateral_drift_m_per_sqrt_s * std::sqrt(dt_s) * (anchored ? 1.0 - t_.contact_anchoring : 1.0);
    hand_m_.x += gauss(drift_rng_, drift);
    hand_m_.z += gauss(drift_rng_, drift);
    exp.peak_force_N = std::max(exp.peak_force_N, o.felt_force_N);

    const double depth = plane_y_m_ - o.tool_m.y;
    if (!withdraw_at_s_) {
      if (feels_force()) {
        // Kinaesthetic force sense is low-pass (tens of Hz); the encoder's
        // force steps do not reach perception, the pop does.
        felt_filtered_N_ += (o.felt_force_N - felt_filtered_N_) * std::min(1.0, dt_s / kForceSenseTau_s);
        peak_force_N_ = std::max(peak_force_N_, felt_filtered_N_);
        // A pop is a drop that stays: the force must remain noticeably below
        // its peak for a moment.
        const bool below = peak_force_N_ > 0.2 && felt_filtered_N_ < peak_force_N_ &&
                           force_change_detected(t_.perception, peak_force_N_, felt_filtered_N_);
        drop_time_s_ = below ? drop_time_s_ + dt_s : 0.0;
        if (drop_time_s_ >= kDropPersistence_s) withdraw_at_s_ = o.t_s + t_.perception.haptic_reaction_time_s;
      } else if (depth + depth_bias_m_ >= kVisualDepthGoal_m) {
        withdraw_at_s_ = o.t_s + t_.perception.visual_reaction_time_s;
      }
      if (depth >= kMaxDepth_m) withdraw_at_s_ = o.t_s;
    }
    if (withdraw_at_s_ && o.t_s >= *withdraw_at_s_) {
      const dvec3 to{hand_m_.x, plane_y_m_ + kHover_m, hand_m_.z};
      const double mt = 0.3 * t_.pace_factor;
      move_ = MinimumJerk{hand_m_, to, mt};
      phase_ = Phase::withdraw;
      phase_start_s_ = o.t_s;
      phase_end_s_ = o.t_s + mt;
    }
  }

  void after_withdraw(const Observation& o, Experience& exp, size_t targets, int next_target) {
    exp.camera_checks += pending_checks_;
    pending_checks_ = 0;
    const bool went_through = next_target > stitched_before_;
    if (!went_through && !feels_force()) {
      // A viewer who is unsure looks again; one who looks sees the miss and repeats the push.
      if (wants_check(depth_sd())) {
        ++exp.camera_checks;
        ++exp.retries;
        phase_ = Phase::aim;
        phase_start_s_ = o.t_s;
        phase_end_s_ = o.t_s + t_.camera_check_time_s * t_.pace_factor;
        return;
      }
    } else if (!went_through) {
      ++exp.retries;  // a felt push that did not pop: push again at the same place
      begin_descend(o);
      return;
    }
    const int next = target_ + 1;
    if (next >= static_cast<int>(targets)) {
      phase_ = Phase::idle;
      return;
    }
    begin_aim(o, next);
  }

  const engine::Model& model_;
  ArmConditions arm_;
  const Traits& t_;
  TremorTrack tremor_;
  // Common random numbers: each stitch draws its aim, endpoint and depth
  // noise from its own stream, and each push its hand drift, all keyed by
  // the trial's stream. The k-th stitch sees the same noise whatever happened
  // before it, so two conditions (an ablation, the other arm) differ by what
  // the condition changes, not by a reshuffled sequence of draws.
  static constexpr std::uint64_t kStitchStream = 1, kDriftStream = 2;
  std::uint64_t stream_seed(std::uint64_t kind, std::uint64_t index) const {
    return streams_seed_ ^ (kind * 0x9e3779b97f4a7c15ULL + index * 0xbf58476d1ce4e5b9ULL);
  }
  std::uint64_t streams_seed_;
  Rng rng_;        // the current stitch's stream
  Rng drift_rng_;  // the current push's stream
  std::uint64_t pushes_ = 0;
  double plane_y_m_ = 0;
  dvec3 center_m_{0.0};
  double tolerance_m_ = 1e-3;
  bool started_ = false;
  Phase phase_ = Phase::aim;
  double phase_start_s_ = 0, phase_end_s_ = 0;
  int target_ = 0;
  int pending_checks_ = 0;
  dvec2 aim_plane_m_{0.0};
  dvec3 hand_m_{0.0};
  dvec3 velocity_{0.0};
  MinimumJerk move_;
  double peak_force_N_ = 0;
  double drop_time_s_ = 0;
  double felt_filtered_N_ = 0;
  double depth_bias_m_ = 0;
  std::optional<double> withdraw_at_s_;
  int stitched_before_ = 0;
};

// ---- Glazing: reach the band, then sweep up the profile while the vase turns,
// holding the target distance against a perceptual error.
class GlazingController {
 public:
  GlazingController(const engine::Model& model, const ArmConditions& arm, const Traits& traits, Rng& rng)
      : model_(model), arm_(arm), t_(traits), tremor_(traits.tremor), rng_(rng) {
    const auto& surface = *model.vase_surface();
    const auto& task = *model.scene().glazing;
    // A careful glazer starts and stops a brush half-width beyond the band so
    // its edges get the full layer.
    const double margin = 0.5 * model.scene().tool.tip_radius_m;
    arc_begin_m_ = std::max(0.0, task.target_band_begin * surface.side_length_m() - margin);
    arc_end_m_ = std::min(surface.side_length_m(), task.target_band_end * surface.side_length_m() + margin);
    distance_m_ = task.target_distance_m;
    const double mid = 0.5 * (arc_begin_m_ + arc_end_m_);
    reference_radius_m_ = surface.side_point_at_arc(mid).x;
    error_.sd = arm.stereo ? t_.glaze_gap_sd_stereo_m : t_.glaze_gap_sd_mono_m;
    error_.value = gauss(rng_, error_.sd);
  }

  dvec3 start_position() { return surface_point(arc_begin_m_, distance_m_ + 0.01); }

  Command update(const Observation& o, double dt_s, Experience&) {
    if (!started_) {
      started_ = true;
      const dvec3 to = surface_point(arc_begin_m_, distance_m_ + error_.value);
      const double mt = std::max(0.1, t_.fitts.movement_time_s(glm::length(to - o.tool_m), 2e-3) * t_.pace_factor);
      reach_ = MinimumJerk{o.tool_m, to, mt};
      reach_end_s_ = o.t_s + mt + t_.perception.visual_reaction_time_s;
    }
    Command c;
    if (o.t_s < reach_end_s_) {
      c.hand_m = reach_.position_m(o.t_s);
      c.hand_velocity_m_per_s = reach_.velocity_m_per_s(o.t_s);
      return c;
    }
    error_.step(rng_, dt_s);
    // Felt contact in the haptic arm tells the hand where the surface is:
    // touching resets the distance error toward zero (a force anchor).
    if (arm_.haptics && t_.haptic_detection && o.felt_force_N > t_.perception.min_detectable_force_N)
      error_.value *= 1.0 - t_.contact_anchoring;
    // The layer laid per turn goes as 1 / (omega r): watching it build up,
    // a glazer slows down where the vase is wide, so the sweep runs at r_ref / r.
    const double rho = std::max(1e-3, side_point(arc_m_).x);
    const double sweep = t_.glaze_sweep_speed_m_per_s / t_.pace_factor * (reference_radius_m_ / rho);
    arc_m_ = std::min(arc_end_m_ + kOvershoot_m, arc_m_ + sweep * dt_s);
    if (arc_m_ < arc_begin_m_) arc_m_ = arc_begin_m_;
    c.hand_m = surface_point(arc_m_, distance_m_ + error_.value) + tremor_.offset_m(o.t_s, dt_s);
    c.hand_velocity_m_per_s = dvec3(0.0, t_.glaze_sweep_speed_m_per_s / t_.pace_factor, 0.0);
    if (arc_m_ >= arc_end_m_ + kOvershoot_m) c.buttons = engine::button_done;
    return c;
  }

 private:
  static constexpr double kOvershoot_m = 2e-3;

  // A point at `offset` along the outward normal from the side at arc length `arc`, on the +x meridian.
  dvec3 surface_point(double arc_m, double offset_m) {
    const auto& s = *model_.vase_surface();
    const double h = 1e-4;
    const dvec2 p = side_point(arc_m);
    const dvec2 a = s.side_point_at_arc(std::max(0.0, arc_m - h));
    const dvec2 b = s.side_point_at_arc(std::min(s.side_length_m(), arc_m + h));
    dvec2 tangent = b - a;
    const double len = glm::length(tangent);
    tangent = len > 0 ? tangent / len : dvec2(0.0, 1.0);
    const dvec2 normal{tangent.y, -tangent.x};  // outward for a profile running base -> rim
    const dvec2 q = p + normal * offset_m;
    return s.base_center_m() + dvec3(q.x, q.y, 0.0);
  }

  // The side point at an arc: a tick's sweep starts where the last one's
  // surface_point ended, so the point is kept for the next tick's radius.
  dvec2 side_point(double arc_m) {
    if (arc_m != cached_arc_m_) {
      cached_arc_m_ = arc_m;
      cached_point_m_ = model_.vase_surface()->side_point_at_arc(arc_m);
    }
    return cached_point_m_;
  }

  const engine::Model& model_;
  ArmConditions arm_;
  const Traits& t_;
  TremorTrack tremor_;
  Rng& rng_;
  double cached_arc_m_ = std::numeric_limits<double>::quiet_NaN();
  dvec2 cached_point_m_{0.0};
  double arc_begin_m_ = 0, arc_end_m_ = 0, arc_m_ = 0, distance_m_ = 0, reference_radius_m_ = 0.04;
  OuNoise error_;
  bool started_ = false;
  MinimumJerk reach_;
  double reach_end_s_ = 0;
};

// The visual arm's device: the desktop mouse puts the tool where the hand
// is, through the MouseMapping quantization the live MouseDevice uses; it
// displays no force.
class SimulatedMouse final : public engine::haptics::Device {
 public:
  std::string_view name() const noexcept override { return "mouse"; }
  const engine::haptics::DeviceLimits& limits() const noexcept override { return limits_; }
  void set_hand(const dvec3& hand_m, std::uint32_t buttons) noexcept {
    hand_m_ = hand_m;
    buttons_ = buttons;
  }
  engine::DeviceSample begin_tick() noexcept override {
    const double period_s = limits_.servo_period_s;
    const double t = static_cast<double>(tick_) * period_s;
    return mapping_.sample(hand_m_, t, tick_++, buttons_, period_s);
  }
  void end_tick(const engine::ForceCommand&) noexcept override {}

 private:
  engine::haptics::DeviceLimits limits_ = engine::haptics::touch_limits();
  MouseMapping mapping_;
  dvec3 hand_m_{0.0};
  std::uint32_t buttons_ = 0;
  std::uint64_t tick_ = 0;
};

// The servo step of a simulated trial: engine::step on the trial's state.
struct TrialStep {
  const engine::Model& model;
  engine::State& state;
  engine::ForceCommand operator()(const engine::DeviceSample& sample, double dt_s) noexcept {
    return engine::step(model, state, sample, dt_s);
  }
};

template <typename Controller>
TrialOutcome run(const TrialSetup& setup, Controller& controller, double time_limit_s) {
  const engine::Model& model = *setup.model;
  TrialOutcome out;
  engine::State state = engine::make_state(model);

  // The device: the simulated Touch for the multimodal arm, the mouse for the
  // visual arm. Either way the tick is ServoCore::tick, as in a live session.
  engine::haptics::SimulatedTouchParams touch_params;
  touch_params.home_position_m = controller.start_position();
  if (setup.touch_substeps) touch_params.substeps = *setup.touch_substeps;
  engine::haptics::SimulatedTouch touch(touch_params);
  touch.set_hand_target(touch_params.home_position_m);
  SimulatedMouse mouse;
  engine::haptics::Device& device =
      setup.arm.haptics ? static_cast<engine::haptics::Device&>(touch) : static_cast<engine::haptics::Device&>(mouse);
  TrialStep step{model, state};
  engine::haptics::ServoCore core(
      device, engine::haptics::bind_step(step), engine::haptics::SafetyParams::for_device(device.limits()),
      engine::haptics::PassivityParams::for_device(device.limits(), setup.arm.haptics && setup.arm.passivity_control));
  const double dt = core.period_s();

  Command command;
  command.hand_m = touch_params.home_position_m;
  const auto telemetry_every = static_cast<std::uint64_t>(std::max(1.0, std::round(1.0 / (setup.telemetry_rate_Hz * dt))));
  const auto max_ticks = static_cast<std::uint64_t>((time_limit_s + 5.0) / dt);
  double felt_N = 0, contact_force_sum = 0;
  std::uint64_t contact_ticks = 0;
  bool done = false;
  for (std::uint64_t tick = 0; tick < max_ticks && !done; ++tick) {
    const double t = static_cast<double>(tick) * dt;
    if (setup.arm.haptics) {
      touch.set_hand_target(command.hand_m, command.hand_velocity_m_per_s);
      touch.set_buttons(command.buttons);
    } else {
      mouse.set_hand(command.hand_m, command.buttons);
    }
    core.tick(t);
    const engine::DeviceSample& sample = core.last().sample;
    // What the stylus displays; a mouse displays none.
    const glm::dvec3 felt_force_N = setup.arm.haptics ? core.last().sent_force_N : glm::dvec3(0.0);
    if (setup.trace)
      setup.trace->push_back(TickTrace{command.hand_m, command.hand_velocity_m_per_s, command.buttons,
                                       core.last().sent_force_N});
    if (setup.arm.haptics) {
      felt_N = glm::length(felt_force_N);
      if (felt_N > 0.01) {
        contact_force_sum += felt_N;
        ++contact_ticks;
      }
    }
    for (const auto& e : state.events) {
      out.events.push_back(e);
      if (e.kind == engine::EventKind::task_done) {
        done = true;
        out.completed = e.flag;
      }
    }
    state.events.clear();
    if (setup.record_telemetry && tick % telemetry_every == 0) {
      study::TelemetrySample s;
      s.t_s = t;
      s.position_m = sample.position_m;
      s.velocity_m_per_s = sample.velocity_m_per_s;
      s.force_commanded_N = core.last().step_force_N;  // what the step asked for
      s.force_sent_N = felt_force_N;                   // what reached the stylus (none for a mouse)
      s.buttons = sample.buttons;
      out.telemetry.push_back(s);
    }
    Observation o{t + dt, sample.position_m, felt_N, &state};
    command = controller.update(o, dt, out.experience);
    out.ticks = tick + 1;
  }
  out.events_dropped = state.events.dropped();
  out.safety = core.safety().counters();
  out.experience.mean_force_N = contact_ticks ? contact_force_sum / static_cast<double>(contact_ticks) : 0.0;
  out.experience.time_pressure = static_cast<double>(out.ticks) * dt / time_limit_s;
  out.metrics = trial_metrics(model, state, {out.experience.camera_checks, out.experience.retries});
  // As a live trial commits it: the core's own count (the virtual clock keeps every interval at one period).
  out.metrics.push_back(servo_overruns_metric(core.last().overruns));
  for (const Metric& m : out.metrics)
    if (m.name == "error_rate_percent") out.experience.error_fraction = m.value / 100.0;
  return out;
}

}  // namespace

TrialOutcome run_trial(const TrialSetup& setup, Rng& rng) {
  CHECK(setup.model != nullptr);
  const auto& scene = setup.model->scene();
  if (scene.embroidery) {
    EmbroideryController c(*setup.model, setup.arm, setup.traits, rng);
    return run(setup, c, scene.embroidery->time_limit_s);
  }
  CHECK(scene.glazing.has_value());
  GlazingController c(*setup.model, setup.arm, setup.traits, rng);
  return run(setup, c, scene.glazing->time_limit_s);
}

}  // namespace heritage::study::participants
