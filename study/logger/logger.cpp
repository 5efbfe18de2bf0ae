#include "study/logger/logger.hpp"

#include <cmath>
#include <map>
#include <vector>

#include "study/store/database.hpp"
#include "study/store/recordings.hpp"

namespace heritage::study {

namespace {

struct TrialTelemetry {
  std::vector<TelemetrySample> pending;
  std::optional<int> next_chunk;  // read from the database on first use (a resumed trial keeps counting)
  bool started = false;
  double first_t_s = 0;
  long long next_n = 0;  // index of the next sample period due
  std::uint64_t dropped = 0;  // samples lost before this trial's next chunk
};

}  // namespace

struct Logger::State {
  State(store::Database database, LoggerChannels& channels, const LoggerOptions& options)
      : db(std::move(database)), ch(channels), options(options) {}
  store::Database db;
  LoggerChannels& ch;
  LoggerOptions options;
  double period_s = 0.01;
  std::size_t chunk_samples = 100;

  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t flush_requested = 0;
  std::uint64_t flush_done = 0;
  bool stopping = false;
  bool stopped = false;
  std::optional<common::Error> error;
  LoggerStats stats;

  // Logger-thread only.
  std::vector<TrialEvent> events;
  std::map<std::int64_t, TrialTelemetry> telemetry;
  std::int64_t last_trial_id = 0;
  double last_t_s = 0;
  std::uint64_t seen_events_dropped = 0;
  std::uint64_t seen_samples_dropped = 0;
  std::uint64_t pending_event_drops = 0;
  LoggerStats local;

  void drain(bool all) {
    // At most one ring's worth per call: a flush then covers everything pushed
    // before it even if the producer keeps going.
    const std::size_t cap_e = ch.events_.capacity(), cap_t = ch.telemetry_.capacity();
    TrialEvent e;
    for (std::size_t i = 0; i < cap_e && ch.events_.pop(e); ++i) {
      events.push_back(e);
      last_trial_id = e.trial_id;
      last_t_s = e.event.time_s;
    }
    TrialSample s;
    const double tolerance_s = period_s * 1e-3;
    for (std::size_t i = 0; i < cap_t && ch.telemetry_.pop(s); ++i) {
      TrialTelemetry& tt = telemetry[s.trial_id];
      last_trial_id = s.trial_id;
      last_t_s = s.sample.t_s;
      if (!tt.started) {
        tt.started = true;
        tt.first_t_s = s.sample.t_s;
        tt.next_n = 0;
      }
      const double due = tt.first_t_s + static_cast<double>(tt.next_n) * period_s;
      if (s.sample.t_s + tolerance_s < due) {
        ++local.samples_decimated;
        continue;
      }
      tt.pending.push_back(s.sample);
      tt.next_n = static_cast<long long>(std::floor((s.sample.t_s - tt.first_t_s) / period_s + 0.5)) + 1;
    }
    (void)all;
    const std::uint64_t ed = ch.events_dropped(), sd = ch.samples_dropped();
    pending_event_drops += ed - seen_events_dropped;
    seen_events_dropped = ed;
    if (sd != seen_samples_dropped && last_trial_id != 0) {
      telemetry[last_trial_id].dropped += sd - seen_samples_dropped;
      seen_samples_dropped = sd;
    }
  }

  bool has_work(bool force) const {
    if (!events.empty() || (force && pending_event_drops > 0 && last_trial_id != 0)) return true;
    for (const auto& [id, tt] : telemetry)
      if (tt.pending.size() >= chunk_samples || (force && (!tt.pending.empty() || tt.dropped > 0))) return true;
    return false;
  }

  common::Result<int> next_chunk_index(std::int64_t trial_id, TrialTelemetry& tt) {
    if (!tt.next_chunk) {
      auto next = store::next_telemetry_chunk_index(db, trial_id);
      HERITAGE_TRY(next);
      tt.next_chunk = *next;
    }
    return (*tt.next_chunk)++;
  }

  common::Status write(bool force) {
    if (!has_work(force)) return {};
    auto tx = store::Transaction::begin(db);
    HERITAGE_TRY(tx);
    std::uint64_t events_written = 0, samples_written = 0, chunks_written = 0, event_drops = 0, sample_drops = 0;
    // Events in runs of one trial each (the ring keeps them in order).
    for (std::size_t i = 0; i < events.size();) {
      std::size_t j = i;
      std::vector<engine::Event> run;
      while (j < events.size() && events[j].trial_id == events[i].trial_id) run.push_back(events[j++].event);
      HERITAGE_TRY(write_events(db, events[i].trial_id, run));
      events_written += run.size();
      i = j;
    }
    if (force && pending_event_drops > 0 && last_trial_id != 0) {
      HERITAGE_TRY(write_event_drops(db, last_trial_id, last_t_s, pending_event_drops));
      event_drops = pending_event_drops;
    }
    std::map<std::int64_t, TrialTelemetry> after = telemetry;  // committed state replaces this only on success
    for (auto& [id, tt] : after) {
      std::size_t offset = 0;
      while (tt.pending.size() - offset >= chunk_samples ||
             (force && (offset < tt.pending.size() || tt.dropped > 0))) {
        const std::size_t n = std::min(chunk_samples, tt.pending.size() - offset);
        auto index = next_chunk_index(id, tt);
        HERITAGE_TRY(index);
        HERITAGE_TRY(write_telemetry_chunk(db, id, *index, options.telemetry_rate_Hz,
                                           std::span<const TelemetrySample>(tt.pending.data() + offset, n), tt.dropped));
        sample_drops += tt.dropped;
        tt.dropped = 0;
        offset += n;
        samples_written += n;
        ++chunks_written;
        if (n == 0) break;
      }
      tt.pending.erase(tt.pending.begin(), tt.pending.begin() + static_cast<std::ptrdiff_t>(offset));
    }
    HERITAGE_TRY(tx->commit());
    telemetry = std::move(after);
    events.clear();
    pending_event_drops -= event_drops;
    local.events_written += events_written;
    local.samples_written += samples_written;
    local.chunks_written += chunks_written;
    local.events_dropped += event_drops;
    local.samples_dropped += sample_drops;
    ++local.transactions;
    return {};
  }
};

Logger::Logger(std::unique_ptr<State> state) : state_(std::move(state)) {}

common::Result<std::unique_ptr<Logger>> Logger::start(const std::filesystem::path& db_path, LoggerChannels& channels,
                                                      const LoggerOptions& options) {
  if (!(options.telemetry_rate_Hz >= 1 && options.telemetry_rate_Hz <= 1000))
    return common::bad_input("telemetry", "rate_Hz", "must be between 1 and 1000 Hz");
  auto db = store::Database::open(db_path, store::OpenOptions{.integrity_check = false, .scratch = options.scratch});
  HERITAGE_TRY(db);
  auto state = std::make_unique<State>(std::move(*db), channels, options);
  state->period_s = 1.0 / options.telemetry_rate_Hz;
  state->chunk_samples = options.chunk_samples > 0 ? static_cast<std::size_t>(options.chunk_samples)
                                                   : static_cast<std::size_t>(std::ceil(options.telemetry_rate_Hz));
  state->events.reserve(channels.events_.capacity());
  std::unique_ptr<Logger> logger(new Logger(std::move(state)));
  logger->thread_ = std::thread([l = logger.get()] { l->run(); });
  return logger;
}

Logger::~Logger() { (void)stop(); }

void Logger::run() {
  State& s = *state_;
  for (;;) {
    std::uint64_t target = 0;
    bool stopping = false;
    {
      std::unique_lock lock(s.mutex);
      s.cv.wait_for(lock, s.options.flush_interval, [&] { return s.flush_requested > s.flush_done || s.stopping; });
      target = s.flush_requested;
      stopping = s.stopping;
    }
    const bool force = stopping || target > s.flush_done;
    s.drain(force);
    common::Status status = s.write(force);
    // Between batches, with nobody waiting on a flush, is the logger's quiet
    // moment: a due checkpoint runs here rather than inside a trial's commit.
    if (status.ok() && !force) {
      auto checkpointed = s.db.checkpoint_if_due();
      if (!checkpointed.ok()) status = checkpointed.error();
      else if (*checkpointed) ++s.local.checkpoints;
    }
    {
      std::lock_guard lock(s.mutex);
      if (!status.ok() && !s.error) s.error = status.error();
      s.stats = s.local;
      if (force) s.flush_done = target;
    }
    s.cv.notify_all();
    if (stopping) return;
  }
}

common::Status Logger::flush() {
  State& s = *state_;
  std::unique_lock lock(s.mutex);
  if (s.stopped) return s.error ? common::Status(*s.error) : common::Status();
  const std::uint64_t ticket = ++s.flush_requested;
  s.cv.notify_all();
  s.cv.wait(lock, [&] { return s.flush_done >= ticket; });
  if (s.error) return *s.error;
  return {};
}

common::Status Logger::stop() {
  State& s = *state_;
  {
    std::lock_guard lock(s.mutex);
    if (s.stopped) return s.error ? common::Status(*s.error) : common::Status();
    s.stopping = true;
  }
  s.cv.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(s.mutex);
  s.stopped = true;
  if (s.error) return *s.error;
  return {};
}

LoggerStats Logger::stats() const {
  std::lock_guard lock(state_->mutex);
  return state_->stats;
}

}  // namespace heritage::study
