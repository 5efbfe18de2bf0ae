// Drives the participant screens headless in the tests: a real Dear ImGui
// 1.86 context with a display size, a built font atlas and no backend, fed
// keyboard and mouse input through ImGuiIO the way a 1.86 platform backend
// does (io.KeyMap/io.KeysDown, io.AddInputCharacter, io.MousePos/MouseDown),
// one frame at a time. It can also capture the text a frame drew (ImGui's
// text log, routed to a clipboard callback) to check what the participant sees.
#pragma once

#include <imgui.h>

#include <functional>
#include <string>
#include <utility>

#include "study/app/ui/screen.hpp"

namespace heritage::testing {

class UiDriver {
 public:
  // draw: what one frame draws (e.g. [&] { screen.draw(); }).
  explicit UiDriver(std::function<void()> draw, float width_px = 1280, float height_px = 800) : draw_(std::move(draw)) {
    IMGUI_CHECKVERSION();
    context_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.LogFilename = nullptr;
    io.DisplaySize = ImVec2(width_px, height_px);
    io.DeltaTime = 1.0f / 60.0f;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    // A backend maps each named key to an index of its own into KeysDown[]; identity here.
    for (int k = 0; k < ImGuiKey_COUNT; ++k) io.KeyMap[k] = k;
    io.SetClipboardTextFn = [](void* user, const char* text) { *static_cast<std::string*>(user) = text; };
    io.GetClipboardTextFn = [](void* user) { return static_cast<std::string*>(user)->c_str(); };
    io.ClipboardUserData = &clipboard_;
    frame();  // windows exist from here on, so the next frame's hover tests see them
  }
  ~UiDriver() { ImGui::DestroyContext(context_); }
  UiDriver(const UiDriver&) = delete;
  UiDriver& operator=(const UiDriver&) = delete;

  void frame() {
    ImGui::NewFrame();
    draw_();
    ImGui::Render();
  }
  // The text one frame drew, in drawing order.
  std::string frame_text() {
    ImGui::NewFrame();
    ImGui::LogToClipboard();
    draw_();
    ImGui::LogFinish();
    ImGui::Render();
    return clipboard_;
  }

  // A key goes down for one frame and up for the next.
  void press(ImGuiKey key, bool shift = false) {
    ImGuiIO& io = ImGui::GetIO();
    io.KeyShift = shift;
    io.KeysDown[key] = true;
    frame();
    io.KeysDown[key] = false;
    frame();
    io.KeyShift = false;
  }
  void press_n(ImGuiKey key, int times) {
    for (int i = 0; i < times; ++i) press(key);
  }
  // A character as the backend's char callback queues it.
  void type(char c) {
    ImGui::GetIO().AddInputCharacter(static_cast<unsigned>(c));
    frame();
  }

  void move(float x, float y) {
    ImGui::GetIO().MousePos = ImVec2(x, y);
    frame();
  }
  void click(float x, float y) {
    ImGuiIO& io = ImGui::GetIO();
    move(x, y);
    io.MouseDown[0] = true;
    frame();
    io.MouseDown[0] = false;
    frame();
  }
  void click(const study::ui::UiRect& r) { click(r.cx(), r.cy()); }
  // Press at (x0, y), move to (x1, y) in `steps` frames, release there.
  void drag(float x0, float x1, float y, int steps = 8) {
    ImGuiIO& io = ImGui::GetIO();
    move(x0, y);
    io.MouseDown[0] = true;
    frame();
    for (int i = 1; i <= steps; ++i) move(x0 + (x1 - x0) * static_cast<float>(i) / static_cast<float>(steps), y);
    io.MouseDown[0] = false;
    frame();
  }

 private:
  std::function<void()> draw_;
  ImGuiContext* context_ = nullptr;
  std::string clipboard_;
};

}  // namespace heritage::testing
