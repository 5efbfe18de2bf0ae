// What every participant-window screen of the session app shares: the result
// of one draw() call, and the screen-space rectangle type in which a screen
// reports where its controls were drawn (for the app's scripted end-to-end
// runs and for the headless tests). It is not a widget toolkit: each screen
// draws itself with Dear ImGui into the current ImGui frame.
//
// Draw one screen per frame, and start drawing the next screen on the frame
// after the previous one reported done: a key press belongs to the frame in
// which it went down, so drawing two screens in that frame would let one
// Enter answer both.
#pragma once

namespace heritage::study::ui {

enum class ScreenResult {
  running,  // keep calling draw() every frame
  done,     // the participant finished; read the screen's result, stop drawing it
};

// An axis-aligned rectangle in ImGui screen coordinates [px]; empty when the
// control was not drawn in the last frame.
struct UiRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return !(x1 > x0 && y1 > y0); }
  float cx() const { return 0.5f * (x0 + x1); }
  float cy() const { return 0.5f * (y0 + y1); }
  bool contains(float x, float y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

}  // namespace heritage::study::ui
