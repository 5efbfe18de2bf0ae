// The events engine::step reports (contact begin/end, puncture, hole exit,
// stitch completed, task done) and the fixed-capacity buffer in State that
// holds them until the caller drains it. The buffer never allocates after
// construction: when it is full, further events are counted as dropped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace heritage::engine {

enum class EventKind : std::uint8_t {
  contact_begin,     // the tool touched the vase; position = proxy
  contact_end,       // the tool left the vase
  puncture,          // the needle went through the fabric; value = force at the pop [N], 0 on re-entry;
                     // flag = re-entry of an existing hole (no yield); position = puncture point
  hole_exit,         // the needle was withdrawn; index = the hole recorded; position = the hole
  stitch_completed,  // an embroidery target was stitched; index = target; value = error [m]
  task_done,         // index = task (0 glazing, 1 embroidery); value = TCT [s]; flag = completed (not timed out)
  // Reported by the live session app (study/app), not by step():
  camera_check,      // the participant rotated the camera to look again; value = rotation [rad]
  paused,            // the trial was paused; index = reason (see study/app/engine_command.hpp)
  resumed,           // the trial went on after a pause
  device_lost,       // the haptic device stopped answering; force zeroed, trial paused
  session_flag,      // a condition of the presentation; index = which (study/app/engine_command.hpp)
};

std::string_view event_kind_name(EventKind kind);

inline constexpr int glazing_task_index = 0;
inline constexpr int embroidery_task_index = 1;

struct Event {
  EventKind kind = EventKind::contact_begin;
  std::uint64_t tick = 0;     // State tick at which it happened
  double time_s = 0;          // [s] State time at which it happened
  glm::dvec3 position_m{0.0};  // [m] scene frame; see EventKind
  double value = 0;           // see EventKind (SI)
  std::int32_t index = -1;    // see EventKind
  bool flag = false;          // see EventKind

  bool operator==(const Event&) const = default;
};

class EventBuffer {
 public:
  EventBuffer() = default;
  explicit EventBuffer(std::size_t capacity) { events_.reserve(capacity); capacity_ = capacity; }

  // Appends without allocating; returns false (and counts a drop) when full.
  bool push(const Event& event) {
    if (events_.size() >= capacity_) {
      ++dropped_;
      return false;
    }
    events_.push_back(event);
    return true;
  }
  void clear() { events_.clear(); }  // keeps the capacity; the dropped count is cumulative

  std::size_t size() const { return events_.size(); }
  bool empty() const { return events_.empty(); }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t dropped() const { return dropped_; }
  const Event& operator[](std::size_t i) const { return events_[i]; }
  auto begin() const { return events_.begin(); }
  auto end() const { return events_.end(); }
  std::size_t memory_bytes() const { return capacity_ * sizeof(Event); }

 private:
  std::vector<Event> events_;
  std::size_t capacity_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace heritage::engine
