// What a session ran with (table session_environment, schema v4): the
// Heritage build, the haptic device with its OpenHaptics version, the OpenXR
// runtime and the GL renderer. The session app records one row each time it
// starts or resumes a session (Session::record_environment); every export's
// provenance lists them. '' stands for a part the session does not use.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct SessionEnvironment {
  std::string recorded_utc;
  std::string heritage_version;
  std::string git_commit;
  std::string haptic_device;        // e.g. "Touch X", "mouse"
  std::string openhaptics_version;  // e.g. "3.5.0", '' without OpenHaptics
  std::string xr_runtime;           // OpenXR runtime name and version, '' without a headset
  std::string gl_renderer;          // GL_RENDERER
  std::string gl_version;           // GL_VERSION
};

// The one INSERT of a session_environment row (chained).
Status insert_session_environment(Database& db, std::int64_t session_id, const SessionEnvironment& env);

struct SessionEnvironmentRow {
  std::string code;  // the participant's
  SessionEnvironment env;
};
// Every recorded environment, by participant code and time (none in a study
// from before schema v4 opened read-only).
Result<std::vector<SessionEnvironmentRow>> session_environments(Database& db);

}  // namespace heritage::study::store
