// `--screenshots DIR`: the documentation's pictures of a session. Each
// task's last trial frame (session-<task>.png, the glaze or the stitches
// there to see) with the console then (session-console.png), and at the
// first device loss the participant's notice (session-device-lost.png) and
// the console (session-console-device-lost.png). The views call in after
// drawing a frame, before swapping its buffers.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "common/log.hpp"
#include "common/result.hpp"

namespace heritage::study::app {

// The current window's back buffer as a top-row-first RGBA PNG.
common::Status write_screenshot(const std::filesystem::path& path, int width_px, int height_px);

class Screenshots {
 public:
  Screenshots(std::optional<std::filesystem::path> dir, common::Log& log) : dir_(std::move(dir)), log_(log) {}

  bool enabled() const { return dir_.has_value(); }
  // The trial of task_id waits for its picture before it ends.
  bool pending(const std::string& task_id) { return dir_ && taken_[task_id] == 0; }

  // After a participant frame during a trial of task_id: its picture once
  // the task is done (task_done of this trial), then the console's; the
  // device-lost notice three frames after the loss (an auto-sized ImGui
  // window shows from its second frame).
  void participant_frame(const std::string& task_id, bool task_done, bool device_lost, std::uint64_t frame,
                         int width_px, int height_px);
  // The device was lost at this frame: the console's picture of it.
  void device_lost(std::uint64_t frame);

  bool console_due() const { return console_due_; }
  // After a console frame: its picture, when one is due.
  void console_frame(int width_px, int height_px);

 private:
  void shoot(const std::string& name, int width_px, int height_px);

  std::optional<std::filesystem::path> dir_;
  common::Log& log_;
  std::map<std::string, int> taken_;
  bool console_due_ = false;
  std::string console_name_ = "session-console.png";
  bool device_lost_taken_ = false;
  std::uint64_t device_lost_frame_ = 0;  // the frame when the device was last lost
};

}  // namespace heritage::study::app
