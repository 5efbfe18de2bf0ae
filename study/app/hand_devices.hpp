// The two devices a live session can run on when no OpenHaptics Touch is
// used, both driven by the desktop mouse through a HandInput the render
// thread publishes (seqlock) and the servo thread reads each tick:
//   - MouseDevice: the visual-only arm. The tool goes where the mouse puts it,
//     through the same MouseMapping quantization the simulated participants
//     use; no force is displayed.
//   - MouseDrivenTouch: the multimodal arm on the simulated Touch (pilots and
//     tests, when the protocol allows it): the mouse moves the hand, the
//     plant feels the engine's force, the tool is where the plant's tip is
//     (the hand follows the mouse with a 50 ms lag: no hand teleports).
// Neither allocates, locks, logs or throws on the servo thread.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "common/seqlock.hpp"
#include "engine/haptics/device.hpp"
#include "engine/haptics/simulated_touch.hpp"
#include "engine/haptics/mouse_mapping.hpp"

namespace heritage::study::app {

struct HandInput {
  glm::dvec3 hand_m{0.0};    // [m] scene frame: where the participant's hand puts the tool
  std::uint32_t buttons = 0; // engine button bits (engine/step.hpp)
};

class MouseDevice final : public engine::haptics::Device {
 public:
  MouseDevice(const common::Seqlock<HandInput>& input, double servo_period_s);
  std::string_view name() const noexcept override { return "mouse"; }
  const engine::haptics::DeviceLimits& limits() const noexcept override { return limits_; }
  engine::DeviceSample begin_tick() noexcept override;
  void end_tick(const engine::ForceCommand&) noexcept override {}  // a mouse displays no force

 private:
  const common::Seqlock<HandInput>& input_;
  double period_s_;
  engine::haptics::DeviceLimits limits_;
  engine::haptics::MouseMapping mapping_;
  std::uint64_t tick_ = 0;
};

class MouseDrivenTouch final : public engine::haptics::Device {
 public:
  MouseDrivenTouch(const common::Seqlock<HandInput>& input, const glm::dvec3& home_m);
  std::string_view name() const noexcept override { return "simulated Touch (mouse hand)"; }
  const engine::haptics::DeviceLimits& limits() const noexcept override { return touch_.limits(); }
  engine::DeviceSample begin_tick() noexcept override;
  void end_tick(const engine::ForceCommand& command) noexcept override { touch_.end_tick(command); }

 private:
  static constexpr double kHandLag_s = 0.05;  // [s] time constant of the hand following the mouse
  const common::Seqlock<HandInput>& input_;
  engine::haptics::SimulatedTouch touch_;
  glm::dvec3 hand_m_{0.0};  // [m] the lagged hand target
};

}  // namespace heritage::study::app
