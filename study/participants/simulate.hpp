// `heritage simulate`: a whole study run by simulated participants, through
// the same code a real study uses. Enrollment and allocation go through
// study::Session::enroll, every trial through engine::step at the servo rate
// (the multimodal arm through SimulatedTouch, passivity and Safety, the
// visual arm through the mouse mapping), events and telemetry through the
// Logger thread, and summaries and questionnaires through the Session API.
// Participants are simulated on `jobs` worker threads, each from its own
// seeded stream, and written in enrollment order by one writer, so the
// database content does not depend on the thread count. Run against an
// existing database of the same protocol, it resumes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "common/log.hpp"
#include "common/result.hpp"

namespace heritage::study {
struct Protocol;
}

namespace heritage::study::participants {

struct SimulateOptions {
  std::filesystem::path protocol_path;
  // When set, this protocol (already parsed, e.g. a power-sim replicate's
  // varied one) is used instead of reading protocol_path, which still names it.
  const Protocol* protocol = nullptr;
  std::filesystem::path db_path;
  std::optional<int> participants;     // default: the protocol's target N
  std::optional<std::uint64_t> seed;   // default: the protocol's seed
  int jobs = 1;
  // The fast path of a power-sim replicate (study/power): no telemetry
  // sampled or stored, and a scratch database (store::OpenOptions::scratch).
  // Events, trials, metrics and questionnaires go through the same code.
  bool record_telemetry = true;
  bool scratch_database = false;
  // Called after each participant is written: (done, total). May be empty.
  std::function<void(int, int)> progress;
};

struct SimulateReport {
  bool resumed = false;          // the database existed
  int enrolled_now = 0;          // participants enrolled by this run
  int completed_now = 0;         // sessions completed by this run
  int interrupted_trials = 0;    // running trials found on resume
  int total_participants = 0;
  std::uint64_t ticks = 0;       // servo ticks simulated
  double simulated_s = 0;        // [s] simulated time
  double wall_s = 0;             // [s]
};

common::Result<SimulateReport> simulate_study(const SimulateOptions& options, common::Log& log);

}  // namespace heritage::study::participants
