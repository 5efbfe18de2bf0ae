#include "engine/event.hpp"

namespace heritage::engine {

std::string_view event_kind_name(EventKind kind) {
  switch (kind) {
    case EventKind::contact_begin: return "contact_begin";
    case EventKind::contact_end: return "contact_end";
    case EventKind::puncture: return "puncture";
    case EventKind::hole_exit: return "hole_exit";
    case EventKind::stitch_completed: return "stitch_completed";
    case EventKind::task_done: return "task_done";
    case EventKind::camera_check: return "camera_check";
    case EventKind::paused: return "paused";
    case EventKind::resumed: return "resumed";
    case EventKind::device_lost: return "device_lost";
    case EventKind::session_flag: return "session_flag";
  }
  return "?";
}

}  // namespace heritage::engine
