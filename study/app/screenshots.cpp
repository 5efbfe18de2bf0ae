#include "study/app/screenshots.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <vector>

#include "engine/render/png_writer.hpp"

namespace heritage::study::app {

common::Status write_screenshot(const std::filesystem::path& path, int width_px, int height_px) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width_px, height_px, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  const std::size_t row = static_cast<std::size_t>(width_px) * 4;
  std::vector<std::uint8_t> flipped(rgba.size());
  for (int y = 0; y < height_px; ++y)
    std::copy_n(rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(height_px - 1 - y)), row,
                flipped.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)));
  return render::write_png_rgba8(path.string(), width_px, height_px, flipped);
}

void Screenshots::shoot(const std::string& name, int width_px, int height_px) {
  if (auto s = write_screenshot(*dir_ / name, width_px, height_px); !s.ok()) log_.warning(s.error().message());
}

void Screenshots::participant_frame(const std::string& task_id, bool task_done, bool device_lost, std::uint64_t frame,
                                    int width_px, int height_px) {
  if (!dir_) return;
  int& taken = taken_[task_id];
  if (taken == 0 && task_done) {
    shoot("session-" + task_id + ".png", width_px, height_px);
    taken = 1;
    console_due_ = true;
  }
  if (device_lost && !device_lost_taken_ && frame >= device_lost_frame_ + 3) {
    shoot("session-device-lost.png", width_px, height_px);
    device_lost_taken_ = true;
  }
}

void Screenshots::device_lost(std::uint64_t frame) {
  device_lost_frame_ = frame;
  if (dir_ && !console_due_) {
    console_name_ = "session-console-device-lost.png";
    console_due_ = true;
  }
}

void Screenshots::console_frame(int width_px, int height_px) {
  if (!console_due_ || !dir_) return;
  shoot(console_name_, width_px, height_px);
  console_due_ = false;
  console_name_ = "session-console.png";
}

}  // namespace heritage::study::app
