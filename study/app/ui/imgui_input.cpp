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

}  // namespace heritage::study::ui::detail
