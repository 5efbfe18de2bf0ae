#include "engine/haptics/servo_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>

#include "common/check.hpp"

namespace heritage::engine::haptics {

ServoCore::ServoCore(Device& device, StepBinding step, const SafetyParams& safety, const PassivityParams& passivity,
                     common::SpscRing<ServoSnapshot>* telemetry, common::Seqlock<ServoSnapshot>* snapshot)
    : device_(device),
      step_(step),
      safety_(safety),
      passivity_(passivity),
      telemetry_(telemetry),
      snapshot_(snapshot),
      period_s_(safety.servo_period_s) {
  CHECK(step_.function != nullptr);
}

void ServoCore::tick(double now_s) noexcept {
  const engine::DeviceSample sample = device_.begin_tick();
  const engine::ForceCommand wanted = step_.function(step_.context, sample, period_s_);
  const engine::ForceCommand damped = passivity_.apply(sample, wanted);
  const engine::ForceCommand sent = safety_.apply(sample, damped, now_s);
  device_.end_tick(sent);
  passivity_.sent(sent);

  last_.sample = sample;
  last_.step_force_N = wanted.force_N;
  last_.sent_force_N = sent.force_N;
  last_.safety = safety_.counters();
  last_.passivity = passivity_.state();
  if (last_.ticks > 0 && now_s - last_.now_s > 1.5 * period_s_) ++last_.overruns;
  last_.now_s = now_s;
  ++last_.ticks;
  if (telemetry_ && !telemetry_->push(last_)) ++last_.telemetry_drops;
  if (snapshot_) snapshot_->store(last_);
}

namespace {

std::int64_t monotonic_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t deadline_ns) noexcept {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

ServoLoop::ServoLoop(ServoCore& core, const ServoLoopParams& params) : core_(core), params_(params) {
  CHECK_GT(params_.period_s, 0.0);
}

ServoLoop::~ServoLoop() { stop(); }

common::Status ServoLoop::start(common::Log& log) {
  CHECK(!thread_.joinable());
  stop_requested_.store(false, std::memory_order_release);
  running_.store(true, std::memory_order_release);
  try {
    thread_ = std::thread([this] { run(); });
  } catch (const std::system_error& e) {
    running_.store(false, std::memory_order_release);
    return common::failure("", "", std::string("could not start the haptic servo thread: ") + e.what());
  }
  pinned_ = false;
  if (params_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(params_.cpu), &set);
    const int rc = pthread_setaffinity_np(thread_.native_handle(), sizeof set, &set);
    pinned_ = rc == 0;
    if (!pinned_)
      log.warning("the haptic servo thread could not be pinned to CPU " + std::to_string(params_.cpu) + " (" +
                  std::strerror(rc) + "); it runs on any CPU");
  }
  realtime_ = false;
  if (params_.try_fifo) {
    sched_param sp{};
    sp.sched_priority = params_.fifo_priority;
    const int rc = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);
    realtime_ = rc == 0;
    if (!realtime_)
      log.warning(std::string("the haptic servo thread runs best effort: SCHED_FIFO was not permitted (") +
                  std::strerror(rc) + "); grant CAP_SYS_NICE or an rtprio limit for real-time scheduling");
  }
  return {};
}

void ServoLoop::stop() {
  stop_requested_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  running_.store(false, std::memory_order_release);
}

void ServoLoop::run() noexcept {
  if (params_.timer_slack_ns > 0) prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(params_.timer_slack_ns), 0, 0, 0);
  const std::int64_t period_ns = static_cast<std::int64_t>(std::llround(params_.period_s * 1e9));
  const std::int64_t start_ns = monotonic_ns();
  std::int64_t deadline_ns = start_ns;
  while (!stop_requested_.load(std::memory_order_acquire)) {
    deadline_ns += period_ns;
    sleep_until_ns(deadline_ns);
    const std::int64_t wake_ns = monotonic_ns();
    stats_.record(wake_ns - deadline_ns);
    core_.tick(static_cast<double>(wake_ns - start_ns) * 1e-9);
    ticks_.fetch_add(1, std::memory_order_release);
    const std::int64_t end_ns = monotonic_ns();
    if (end_ns > deadline_ns + period_ns) {
      stats_.record_overrun();
      // Skip the deadlines already past rather than running a burst of ticks.
      const std::int64_t behind = (end_ns - deadline_ns) / period_ns;
      stats_.record_missed(static_cast<std::uint64_t>(behind));
      deadline_ns += behind * period_ns;
    }
  }
  elapsed_s_ = static_cast<double>(monotonic_ns() - start_ns) * 1e-9;
}

}  // namespace heritage::engine::haptics
