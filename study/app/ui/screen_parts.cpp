#include "study/app/ui/screen_parts.hpp"

namespace heritage::study::ui::detail {

void begin_screen(const char* window_id, UiRect area, bool scroll_to_top) {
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
  if (scroll_to_top) ImGui::SetScrollY(0.0f);
}

void heading(const std::string& text) {
  ImGui::SetWindowFontScale(1.3f);
  ImGui::TextUnformatted(text.c_str());
  ImGui::SetWindowFontScale(1.0f);
  ImGui::Separator();
  ImGui::Spacing();
}

void wrapped(const char* text) {
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextUnformatted(text);
  ImGui::PopTextWrapPos();
}

void refusal(const std::string& text) {
  if (text.empty()) return;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.95f, 0.35f, 0.3f, 1.0f));
  wrapped(text.c_str());
  ImGui::PopStyleColor();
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
