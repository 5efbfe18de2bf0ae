#include "study/app/hand_devices.hpp"

#include <algorithm>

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
    : input_(input), touch_(touch_at(home_m)), hand_m_(home_m) {
  touch_.set_hand_target(home_m);
}

engine::DeviceSample MouseDrivenTouch::begin_tick() noexcept {
  const HandInput in = input_.load();
  // The mouse moves in frame-sized jumps a hand cannot make: the hand
  // follows them through a first-order lag (kHandLag_s), so the plant is not
  // kicked past Safety's velocity limit by every mouse event.
  const double dt = touch_.limits().servo_period_s;
  const glm::dvec3 previous = hand_m_;
  hand_m_ += (in.hand_m - hand_m_) * std::min(1.0, dt / kHandLag_s);
  touch_.set_hand_target(hand_m_, (hand_m_ - previous) / dt);
  touch_.set_buttons(in.buttons);
  return touch_.begin_tick();
}

}  // namespace heritage::study::app
