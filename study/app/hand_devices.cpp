#include "study/app/hand_devices.hpp"

namespace heritage::study::app {

MouseDevice::MouseDevice(const common::Seqlock<HandInput>& input, double servo_period_s)
    : input_(input), period_s_(servo_period_s), limits_(engine::haptics::touch_limits()) {}

engine::DeviceSample MouseDevice::begin_tick() noexcept {
  const HandInput in = input_.load();
  const double t = static_cast<double>(tick_) * period_s_;
  return mapping_.sample(in.hand_m, t, tick_++, in.buttons, period_s_);
}

namespace {
engine::haptics::SimulatedTouchParams touch_at(const glm::dvec3& home_m) {
  engine::haptics::SimulatedTouchParams p;
  p.home_position_m = home_m;
  return p;
}
}  // namespace

MouseDrivenTouch::MouseDrivenTouch(const common::Seqlock<HandInput>& input, const glm::dvec3& home_m)
    : input_(input), touch_(touch_at(home_m)) {
  touch_.set_hand_target(home_m);
}

engine::DeviceSample MouseDrivenTouch::begin_tick() noexcept {
  const HandInput in = input_.load();
  // No target velocity: the mouse moves in frame-sized jumps, which the
  // grip spring smooths; their finite difference would kick the plant.
  touch_.set_hand_target(in.hand_m);
  touch_.set_buttons(in.buttons);
  return touch_.begin_tick();
}

}  // namespace heritage::study::app
