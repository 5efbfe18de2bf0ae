// The logger thread: it drains the engine's SPSC event and telemetry rings
// into SQLite in batched transactions, on its own connection. Telemetry is
// decimated to the protocol's rate and stored in chunked BLOBs
// (telemetry.hpp); samples and events lost because a ring was full are
// counted by the producer and stored with the data, never hidden.
// Session::end_trial calls flush() (as its FlushFn) so that a trial's summary
// commits only after its events are in the database.
//
// Producer side (the haptic servo thread): LoggerChannels::offer_event and
// offer_sample never allocate, lock or block. Consumer side: Logger only.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "common/result.hpp"
#include "common/spsc_ring.hpp"
#include "engine/event.hpp"
#include "study/logger/telemetry.hpp"

namespace heritage::study {

struct TrialEvent {
  std::int64_t trial_id = 0;  // from Session::begin_trial
  engine::Event event;
};

struct TrialSample {
  std::int64_t trial_id = 0;
  TelemetrySample sample;
};

// The two rings and their drop counters, shared by one producer thread and the logger.
class LoggerChannels {
 public:
  LoggerChannels(std::size_t event_capacity, std::size_t telemetry_capacity)
      : events_(event_capacity), telemetry_(telemetry_capacity) {}

  // Producer only. A full ring counts a drop instead of blocking.
  void offer_event(const TrialEvent& e) noexcept {
    if (!events_.push(e)) events_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  void offer_sample(const TrialSample& s) noexcept {
    if (!telemetry_.push(s)) samples_dropped_.fetch_add(1, std::memory_order_relaxed);
  }

  // Producer only, for producers that may wait (simulated time, benchmarks):
  // false when full, and nothing is counted.
  bool try_offer_sample(const TrialSample& s) noexcept { return telemetry_.push(s); }
  bool try_offer_event(const TrialEvent& e) noexcept { return events_.push(e); }

  std::uint64_t events_dropped() const noexcept { return events_dropped_.load(std::memory_order_relaxed); }
  std::uint64_t samples_dropped() const noexcept { return samples_dropped_.load(std::memory_order_relaxed); }

 private:
  friend class Logger;
  common::SpscRing<TrialEvent> events_;
  common::SpscRing<TrialSample> telemetry_;
  std::atomic<std::uint64_t> events_dropped_{0};
  std::atomic<std::uint64_t> samples_dropped_{0};
};

struct LoggerOptions {
  double telemetry_rate_Hz = 100;  // the protocol's rate; faster producers are decimated to it
  int chunk_samples = 0;           // samples per BLOB; 0: one second at the rate
  std::chrono::milliseconds flush_interval{50};  // longest a record waits before its batch commits
  bool scratch = false;  // a throwaway database (store::OpenOptions::scratch)
};

struct LoggerStats {
  std::uint64_t events_written = 0;
  std::uint64_t samples_written = 0;
  std::uint64_t samples_decimated = 0;  // received faster than the rate and not stored, by design
  std::uint64_t chunks_written = 0;
  std::uint64_t transactions = 0;
  std::uint64_t checkpoints = 0;        // WAL checkpoints run between batches (store/database.hpp)
  std::uint64_t events_dropped = 0;     // stored as logger.events_dropped events
  std::uint64_t samples_dropped = 0;    // stored in telemetry_chunk.dropped_count
};

class Logger {
 public:
  // Opens its own connection to the study database and starts the thread.
  static common::Result<std::unique_ptr<Logger>> start(const std::filesystem::path& db_path, LoggerChannels& channels,
                                                       const LoggerOptions& options);
  ~Logger();  // stop()
  Logger(const Logger&) = delete;
  Logger& operator=(const Logger&) = delete;

  // Blocks until everything pushed before the call is committed (partial
  // telemetry chunks included). Returns the logger's first write error, if any.
  common::Status flush();
  // Flushes and joins the thread. Idempotent.
  common::Status stop();
  LoggerStats stats() const;

 private:
  struct State;
  Logger(std::unique_ptr<State> state);
  void run();
  std::unique_ptr<State> state_;
  std::thread thread_;
};

}  // namespace heritage::study
