// The pieces every participant screen is drawn from: its full-area window,
// its heading, wrapped body text, the red line that says why an answer was
// refused, and a button framed when it has the keyboard's highlight. An
// implementation detail of heritage_app_ui, not part of the app's API.
#pragma once

#include <imgui.h>

#include <string>

#include "study/app/ui/screen.hpp"

namespace heritage::study::ui::detail {

// Opens a borderless window covering `area` (the main viewport when empty)
// that ImGui's own keyboard navigation leaves alone, so only the screen's
// keys act; scroll_to_top resets the scroll the window kept from an earlier
// screen or page. Always pair with ImGui::End().
void begin_screen(const char* window_id, UiRect area, bool scroll_to_top);

void heading(const std::string& text);  // larger text over a separator
void wrapped(const char* text);         // wraps at the window's edge
void refusal(const std::string& text);  // red and wrapped; nothing when empty

UiRect last_item_rect();
// A button drawn with a thick frame when `highlighted` (keyboard focus or
// the current choice). Returns true when clicked.
bool framed_button(const char* label, const ImVec2& size, bool highlighted);

}  // namespace heritage::study::ui::detail
