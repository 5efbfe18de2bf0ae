// Helpers the participant screens share for reading this frame's keys and
// typed characters from Dear ImGui 1.86 (io.KeyMap / io.KeysDown, the
// backend-filled input queue) and for opening a screen's full-area window.
// An implementation detail of heritage_app_ui, not part of the app's API.
#pragma once

#include <imgui.h>

#include <optional>

#include "study/app/ui/screen.hpp"

namespace heritage::study::ui::detail {

// Keys are read only when no text field elsewhere in the same ImGui context
// is taking keyboard input (io.WantTextInput of the previous frame).
bool keyboard_free();
// A press of the named key this frame (repeat: count auto-repeats while held).
// False when the backend has not mapped the key (io.KeyMap[key] < 0).
bool key_pressed(ImGuiKey key, bool repeat = false);
bool enter_pressed();  // Enter or keypad Enter, no repeat
// The last character '1'..'9' typed this frame, if any (from the character queue).
std::optional<int> typed_digit();

// Opens a borderless window covering `area` (the main viewport when empty)
// that ImGui's own keyboard navigation leaves alone, so only the screen's
// keys act. Always pair with ImGui::End().
void begin_screen(const char* window_id, UiRect area);

UiRect last_item_rect();
// A button drawn with a thick frame when `highlighted` (keyboard focus or
// the current choice). Returns true when clicked.
bool framed_button(const char* label, const ImVec2& size, bool highlighted);

}  // namespace heritage::study::ui::detail
