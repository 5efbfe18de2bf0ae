// A fake OpenHaptics runtime for the tests: the same C entry points as
// libHD.so, a 1 kHz scheduler thread that calls the scheduled callbacks, and
// a simulated plant (a 1-D-per-axis mass-damper in mm, as HD reports). It
// exists so that the real dlopen/dlsym, frame and scheduler path of
// OpenHapticsDevice runs in CI. FAKE_HD_FAIL=init|scheduler makes the
// corresponding call fail with HD_COMM_ERROR / HD_TIMER_ERROR.
//
// Device loss mid-session (for the session app's fault tests):
//   FAKE_HD_FAULT_FILE=PATH  while PATH exists the device is lost: every HD
//                            call in a frame reports HD_COMM_ERROR and the
//                            motors hold no force; when PATH is removed the
//                            device answers again;
//   FAKE_HD_FAULT_MODE=stall the scheduler stops calling the callbacks while
//                            lost, instead of reporting errors (default: error);
//   FAKE_HD_HAND_MM=x,y,z    where the simulated hand holds the tip [mm]
//                            (default 10,10,10);
//   FAKE_HD_REPORT=PATH      written when the scheduler stops and when the
//                            device is disabled: one `key value` per line with
//                            the forces the runtime was sent (see write_report).
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/haptics/detail/hd_api.hpp"

using namespace heritage::engine::haptics::hd;

namespace {

struct Callback {
  HDSchedulerCallback fn;
  void* data;
  HDSchedulerHandle id;
  bool done;
};

struct FakeState {
  std::mutex mutex;  // guards callbacks; the fake is not real-time code
  std::vector<Callback> callbacks;
  HDSchedulerHandle next_id = 1;
  std::thread scheduler;
  std::atomic<bool> running{false};
  bool initialised = false;
  bool force_enabled = false;
  bool in_frame = false;
  HDErrorInfo error{kSuccess, 0, 0};
  // Plant, mm and N.
  double position_mm[3] = {0, 0, 0};
  double velocity_mm_per_s[3] = {0, 0, 0};
  double force_N[3] = {0, 0, 0};
  double hand_mm[3] = {10, 10, 10};
  std::atomic<std::uint64_t> frames{0};
  // Device loss (FAKE_HD_FAULT_FILE).
  std::atomic<bool> lost{false};
  std::atomic<std::uint64_t> losses{0};                 // times the device went lost
  std::atomic<std::uint64_t> forces_set{0};             // hdSetDoublev(HD_CURRENT_FORCE) calls
  std::atomic<std::uint64_t> nonzero_before_loss{0};    // ... with a nonzero force, before the first loss
  std::atomic<std::uint64_t> forces_while_lost{0};      // ... while lost
  std::atomic<std::uint64_t> nonzero_while_lost{0};     // ... nonzero, while lost
  std::atomic<std::uint64_t> forces_since_loss{0};      // ... since the first loss
  std::atomic<std::uint64_t> nonzero_since_loss{0};     // ... nonzero, since the first loss
  std::atomic<std::uint64_t> callbacks_while_lost{0};   // callbacks the scheduler ran while lost
};

FakeState& state() {
  static FakeState s;  // one device per process, as the real runtime
  return s;
}

bool fail(const char* what) {
  const char* f = std::getenv("FAKE_HD_FAIL");
  return f && std::strcmp(f, what) == 0;
}

void set_error(HDerror code, int internal = 0) {
  if (state().error.errorCode == kSuccess) state().error = HDErrorInfo{code, internal, 0};
}

// A lost device's calls fail as an unplugged Touch's do.
bool lost_call() {
  if (!state().lost.load()) return false;
  set_error(kCommError, -1);
  return true;
}

bool fault_file_exists() {
  const char* f = std::getenv("FAKE_HD_FAULT_FILE");
  struct stat st;
  return f && *f && ::stat(f, &st) == 0;
}

bool stall_mode() {
  const char* m = std::getenv("FAKE_HD_FAULT_MODE");
  return m && std::strcmp(m, "stall") == 0;
}

// `key value` lines; the session app tests read them after the app exits.
void write_report() {
  const char* path = std::getenv("FAKE_HD_REPORT");
  if (!path || !*path) return;
  FakeState& s = state();
  std::FILE* f = std::fopen(path, "w");
  if (!f) return;
  std::fprintf(f, "frames %llu\n", static_cast<unsigned long long>(s.frames.load()));
  std::fprintf(f, "losses %llu\n", static_cast<unsigned long long>(s.losses.load()));
  std::fprintf(f, "forces_set %llu\n", static_cast<unsigned long long>(s.forces_set.load()));
  std::fprintf(f, "nonzero_before_loss %llu\n", static_cast<unsigned long long>(s.nonzero_before_loss.load()));
  std::fprintf(f, "forces_while_lost %llu\n", static_cast<unsigned long long>(s.forces_while_lost.load()));
  std::fprintf(f, "nonzero_while_lost %llu\n", static_cast<unsigned long long>(s.nonzero_while_lost.load()));
  std::fprintf(f, "forces_since_loss %llu\n", static_cast<unsigned long long>(s.forces_since_loss.load()));
  std::fprintf(f, "nonzero_since_loss %llu\n", static_cast<unsigned long long>(s.nonzero_since_loss.load()));
  std::fprintf(f, "callbacks_while_lost %llu\n", static_cast<unsigned long long>(s.callbacks_while_lost.load()));
  std::fprintf(f, "last_force_N %.17g %.17g %.17g\n", s.force_N[0], s.force_N[1], s.force_N[2]);
  std::fclose(f);
}

void step_plant(double dt_s) {
  FakeState& s = state();
  const double mass_kg = 0.045, damping_Ns_per_m = 0.2, hand_k_N_per_m = 100.0;
  // A lost device's motors hold no force (the amplifier is off or unreachable).
  const bool motors = s.force_enabled && !s.lost.load();
  for (int a = 0; a < 3; ++a) {
    const double x_m = s.position_mm[a] * 1e-3, v_m = s.velocity_mm_per_s[a] * 1e-3;
    const double f = (motors ? s.force_N[a] : 0.0) - damping_Ns_per_m * v_m - hand_k_N_per_m * (x_m - s.hand_mm[a] * 1e-3);
    const double v_new = v_m + f / mass_kg * dt_s;
    s.velocity_mm_per_s[a] = v_new * 1e3;
    s.position_mm[a] = (x_m + v_new * dt_s) * 1e3;
  }
}

void scheduler_loop() {
  FakeState& s = state();
  auto next = std::chrono::steady_clock::now();
  while (s.running.load()) {
    next += std::chrono::microseconds(1000);
    std::this_thread::sleep_until(next);
    const bool lost = fault_file_exists();
    if (lost && !s.lost.load()) ++s.losses;
    s.lost.store(lost);
    if (lost && stall_mode()) {
      step_plant(1e-3);
      continue;
    }
    std::vector<Callback> now;
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      now = s.callbacks;
    }
    for (auto& c : now) {
      if (c.done) continue;
      if (lost) ++s.callbacks_while_lost;
      if (c.fn(c.data) == kCallbackDone) {
        std::lock_guard<std::mutex> lock(s.mutex);
        for (auto& k : s.callbacks)
          if (k.id == c.id) k.done = true;
      }
    }
    step_plant(1e-3);
  }
}

}  // namespace

extern "C" {

__attribute__((visibility("default"))) HHD hdInitDevice(const char* /*config*/) {
  if (fail("init")) {
    set_error(kCommError, -5);
    return kInvalidHandle;
  }
  if (state().initialised) {
    set_error(kDeviceAlreadyInitiated);
    return kInvalidHandle;
  }
  state().initialised = true;
  if (const char* hand = std::getenv("FAKE_HD_HAND_MM")) {
    double h[3];
    if (std::sscanf(hand, "%lf,%lf,%lf", &h[0], &h[1], &h[2]) == 3) std::memcpy(state().hand_mm, h, sizeof h);
  }
  std::memcpy(state().position_mm, state().hand_mm, sizeof state().hand_mm);
  return 0;
}

__attribute__((visibility("default"))) void hdDisableDevice(HHD h) {
  if (h != 0 || !state().initialised) return set_error(kBadHandle);
  state().initialised = false;
  state().force_enabled = false;
  write_report();
}

__attribute__((visibility("default"))) void hdEnable(HDenum cap) {
  if (cap == kForceOutput) state().force_enabled = true;
  else set_error(kInvalidEnum);
}

__attribute__((visibility("default"))) HDSchedulerHandle hdScheduleAsynchronous(HDSchedulerCallback fn, void* data, HDushort) {
  std::lock_guard<std::mutex> lock(state().mutex);
  const HDSchedulerHandle id = state().next_id++;
  state().callbacks.push_back(Callback{fn, data, id, false});
  return id;
}

__attribute__((visibility("default"))) void hdUnschedule(HDSchedulerHandle id) {
  std::lock_guard<std::mutex> lock(state().mutex);
  auto& v = state().callbacks;
  for (auto it = v.begin(); it != v.end(); ++it)
    if (it->id == id) {
      v.erase(it);
      return;
    }
}

__attribute__((visibility("default"))) void hdStartScheduler() {
  if (fail("scheduler")) return set_error(kTimerError);
  if (state().running.exchange(true)) return;
  state().scheduler = std::thread(scheduler_loop);
}

__attribute__((visibility("default"))) void hdStopScheduler() {
  if (!state().running.exchange(false)) return;
  if (state().scheduler.joinable()) state().scheduler.join();
  write_report();
}

__attribute__((visibility("default"))) void hdBeginFrame(HHD h) {
  if (h != 0 || !state().initialised) return set_error(kBadHandle);
  if (state().in_frame) return set_error(kIllegalBegin);
  state().in_frame = true;
  lost_call();
}

__attribute__((visibility("default"))) void hdEndFrame(HHD h) {
  if (h != 0) return set_error(kBadHandle);
  if (!state().in_frame) return set_error(kIllegalEnd);
  state().in_frame = false;
  state().frames.fetch_add(1);
  lost_call();
}

__attribute__((visibility("default"))) void hdGetDoublev(HDenum what, HDdouble* out) {
  FakeState& s = state();
  if ((what == kCurrentPosition || what == kCurrentVelocity || what == kCurrentForce) && lost_call()) return;
  switch (what) {
    case kCurrentPosition: std::memcpy(out, s.position_mm, sizeof s.position_mm); break;
    case kCurrentVelocity: std::memcpy(out, s.velocity_mm_per_s, sizeof s.velocity_mm_per_s); break;
    case kCurrentForce: std::memcpy(out, s.force_N, sizeof s.force_N); break;
    case kNominalMaxStiffness: *out = 0.5; break;          // N/mm
    case kNominalMaxDamping: *out = 0.003; break;          // N*s/mm
    case kNominalMaxForce: *out = 3.3; break;              // N
    case kNominalMaxContinuousForce: *out = 0.88; break;   // N
    default: set_error(kInvalidEnum);
  }
}

__attribute__((visibility("default"))) void hdGetIntegerv(HDenum what, HDint* out) {
  if (what == kCurrentButtons) *out = 1;
  else set_error(kInvalidEnum);
}

__attribute__((visibility("default"))) void hdSetDoublev(HDenum what, const HDdouble* in) {
  if (what != kCurrentForce) return set_error(kInvalidEnum);
  if (!state().in_frame) return set_error(kInvalidOperation);
  FakeState& s = state();
  const bool nonzero = in[0] != 0.0 || in[1] != 0.0 || in[2] != 0.0;
  ++s.forces_set;
  if (s.losses == 0 && nonzero) ++s.nonzero_before_loss;
  if (s.losses > 0) {
    ++s.forces_since_loss;
    if (nonzero) ++s.nonzero_since_loss;
  }
  if (s.lost.load()) {
    ++s.forces_while_lost;
    if (nonzero) ++s.nonzero_while_lost;
    lost_call();
  }
  std::memcpy(s.force_N, in, sizeof s.force_N);
}

__attribute__((visibility("default"))) HDErrorInfo hdGetError() {
  const HDErrorInfo e = state().error;
  state().error = HDErrorInfo{kSuccess, 0, 0};
  return e;
}

// Test hooks (not part of HD).
__attribute__((visibility("default"))) std::uint64_t fake_hd_frames() { return state().frames.load(); }
__attribute__((visibility("default"))) void fake_hd_last_force(double* out) { std::memcpy(out, state().force_N, sizeof state().force_N); }
__attribute__((visibility("default"))) std::uint64_t fake_hd_nonzero_forces_while_lost() { return state().nonzero_while_lost.load(); }
__attribute__((visibility("default"))) std::uint64_t fake_hd_nonzero_forces_before_loss() { return state().nonzero_before_loss.load(); }

}  // extern "C"
