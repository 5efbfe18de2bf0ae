#include "study/app/ui/imgui_input.hpp"

namespace heritage::study::ui::detail {

bool keyboard_free() { return !ImGui::GetIO().WantTextInput; }

bool key_pressed(ImGuiKey key, bool repeat) {
  const int index = ImGui::GetKeyIndex(key);
  return index >= 0 && keyboard_free() && ImGui::IsKeyPressed(index, repeat);
}

bool enter_pressed() { return key_pressed(ImGuiKey_Enter) || key_pressed(ImGuiKey_KeyPadEnter); }

std::optional<int> typed_digit() {
  if (!keyboard_free()) return std::nullopt;
  std::optional<int> digit;
  for (const ImWchar c : ImGui::GetIO().InputQueueCharacters)
    if (c >= '1' && c <= '9') digit = static_cast<int>(c - '0');
  return digit;
}

void begin_screen(const char* window_id, UiRect area) {
  if (area.empty()) {
    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    area = {viewport->WorkPos.x, viewport->WorkPos.y, viewport->WorkPos.x + viewport->WorkSize.x,
            viewport->WorkPos.y + viewport->WorkSize.y};
  }
  ImGui::SetNextWindowPos(ImVec2(area.x0, area.y0));
  ImGui::SetNextWindowSize(ImVec2(area.x1 - area.x0, area.y1 - area.y0));
  // Scrolls (wheel, scrollbar) when the area is too small; no title, no resizing.
  constexpr ImGuiWindowFlags flags = ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize |
                                     ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoMove |
                                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoNav;
  ImGui::Begin(window_id, nullptr, flags);
}

UiRect last_item_rect() {
  const ImVec2 a = ImGui::GetItemRectMin();
  const ImVec2 b = ImGui::GetItemRectMax();
  return {a.x, a.y, b.x, b.y};
}

bool framed_button(const char* label, const ImVec2& size, bool highlighted) {
  if (highlighted) {
    ImGui::PushStyleVar(ImGuiStyleVar_FrameBorderSize, 3.0f);
    ImGui::PushStyleColor(ImGuiCol_Border, ImGui::GetStyleColorVec4(ImGuiCol_NavHighlight));
    ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
  }
  const bool clicked = ImGui::Button(label, size);
  if (highlighted) {
    ImGui::PopStyleColor(2);
    ImGui::PopStyleVar();
  }
  return clicked;
}

}  // namespace heritage::study::ui::detail
