// `heritage session run`: the interactive session of one enrolled
// participant. It opens the participant window (GLFW, OpenGL 4.5 core: the
// live scene, the task instructions and the questionnaires) and the
// experimenter console (a second GLFW window with Dear ImGui), and runs the
// participant's tasks in the allocated within order and condition through
// study::Session, then the NASA-TLX and realism questionnaires; an
// interrupted session resumes where it stopped (Session::resume marks a
// trial left `running` interrupted).
//
// The parts, one role each: SessionController (session_controller.hpp, no
// GL: the steps, trials, questionnaires, abort and withdraw), DeviceLink
// (device_link.hpp: device choice and loss, the servo and logger threads),
// ParticipantView with its Headset (participant_view.hpp, headset.hpp),
// ConsoleView (console_view.hpp), FrameTiming and Screenshots
// (frame_timing.hpp, screenshots.hpp). session_app.cpp opens them in order
// and runs the frame loop.
//
// Threads (DESIGN.md): the haptic servo thread (ServoLoop, or the
// OpenHaptics scheduler) runs LiveEngine: engine::step, passivity, Safety,
// events and telemetry into the logger's rings, the snapshot out; this thread
// (the render thread, GLFW's main thread) draws and runs the study; the
// Logger thread writes the rings to SQLite. Study -> engine commands go
// through LiveEngine's SPSC queue. No other path reaches the database or
// the device.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include "common/log.hpp"
#include "common/result.hpp"

namespace heritage::study::app {

struct SessionAppOptions {
  std::filesystem::path db_path;
  std::string participant_code;
  int width_px = 1280;                 // participant window
  int height_px = 720;
  bool console = true;                 // open the experimenter console window
  std::string libhd = "libHD.so";      // the OpenHaptics runtime for the multimodal arm
  bool render = true;                  // false: the participant view is not drawn (timing baseline)
  std::optional<std::filesystem::path> measure_path;  // write the timing figures (JSON) here at exit
  double measure_seconds = 0;          // > 0: end the session window after this long in the first trial
  std::optional<std::filesystem::path> screenshot_dir;  // PNGs of each task's last frame and of the console then
};

struct SessionAppReport {
  std::string final_state;       // the session's state at exit (complete, withdrawn, task, ...)
  int interrupted_trials = 0;    // marked interrupted when the session resumed
  int trials_committed = 0;      // by this run
  bool window_closed = false;    // the participant window was closed before the end
};

// progress: one line per step ("heritage session: trial glazing 1 started"),
// for the experimenter's terminal and for tests that drive the window.
common::Result<SessionAppReport> run_session_app(const SessionAppOptions& options, common::Log& log,
                                                 std::ostream& progress);

}  // namespace heritage::study::app
