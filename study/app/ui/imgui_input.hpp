// Reading this frame's keys and typed characters from Dear ImGui 1.86 for
// the participant screens (io.KeyMap / io.KeysDown and the character queue
// the platform backend fills). An implementation detail of heritage_app_ui,
// not part of the app's API.
#pragma once

#include <imgui.h>

#include <optional>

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

}  // namespace heritage::study::ui::detail
