// Where the experimenter console's controls sit, in pixels from the top-left
// of the console window: fixed, at the top, so that they never move as
// notices (device lost, stereo preview) come and go, and so that the session
// app's tests can click them where the console draws them. Only positions;
// what each control does is the session app's business.
#pragma once

namespace heritage::study::app::console_layout {

struct Rect {
  float x_px, y_px, width_px, height_px;
  constexpr float center_x_px() const { return x_px + width_px / 2; }
  constexpr float center_y_px() const { return y_px + height_px / 2; }
};

inline constexpr Rect start{8, 28, 96, 24};    // "Start trial" (instructions)
inline constexpr Rect pause{110, 28, 72, 24};  // "Pause" (trial running)
inline constexpr Rect resume{188, 28, 72, 24}; // "Resume" (trial paused; refused while the device is lost)
inline constexpr Rect next{266, 28, 160, 24};  // "Next (end trial now)": commit the trial, go on
inline constexpr Rect reason{8, 58, 418, 22};  // the reason text field for abort task, abort and withdraw
inline constexpr Rect abort{8, 86, 130, 24};   // "Abort session": the session ends `aborted`
inline constexpr Rect withdraw{144, 86, 170, 24};  // "Withdraw participant": ends `withdrawn`, reason stored
inline constexpr Rect abort_task{320, 86, 106, 24};  // "Abort task": this task ends, the session goes on (reason required)
inline constexpr float status_y_px = 118;      // the status lines start here

}  // namespace heritage::study::app::console_layout
