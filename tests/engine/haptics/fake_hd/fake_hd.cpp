// A fake OpenHaptics runtime for the tests: the same C entry points as
// libHD.so, a 1 kHz scheduler thread that calls the scheduled callbacks, and
// a simulated plant (a 1-D-per-axis mass-damper in mm, as HD reports). It
// exists so that the real dlopen/dlsym, frame and scheduler path of
// OpenHapticsDevice runs in CI. FAKE_HD_FAIL=init|scheduler makes the
// corresponding call fail with HD_COMM_ERROR / HD_TIMER_ERROR.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/haptics/hd_api.hpp"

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
  std::atomic<std::uint64_t> frames{0};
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

void step_plant(double dt_s) {
  FakeState& s = state();
  const double mass_kg = 0.045, damping_Ns_per_m = 0.2, hand_k_N_per_m = 100.0;
  for (int a = 0; a < 3; ++a) {
    const double x_m = s.position_mm[a] * 1e-3, v_m = s.velocity_mm_per_s[a] * 1e-3;
    const double f = (s.force_enabled ? s.force_N[a] : 0.0) - damping_Ns_per_m * v_m - hand_k_N_per_m * (x_m - 0.01);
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
    std::vector<Callback> now;
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      now = s.callbacks;
    }
    for (auto& c : now) {
      if (c.done) continue;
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
  state().position_mm[0] = state().position_mm[1] = state().position_mm[2] = 10.0;
  return 0;
}

__attribute__((visibility("default"))) void hdDisableDevice(HHD h) {
  if (h != 0 || !state().initialised) return set_error(kBadHandle);
  state().initialised = false;
  state().force_enabled = false;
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
}

__attribute__((visibility("default"))) void hdBeginFrame(HHD h) {
  if (h != 0 || !state().initialised) return set_error(kBadHandle);
  if (state().in_frame) return set_error(kIllegalBegin);
  state().in_frame = true;
}

__attribute__((visibility("default"))) void hdEndFrame(HHD h) {
  if (h != 0) return set_error(kBadHandle);
  if (!state().in_frame) return set_error(kIllegalEnd);
  state().in_frame = false;
  state().frames.fetch_add(1);
}

__attribute__((visibility("default"))) void hdGetDoublev(HDenum what, HDdouble* out) {
  FakeState& s = state();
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
  std::memcpy(state().force_N, in, sizeof state().force_N);
}

__attribute__((visibility("default"))) HDErrorInfo hdGetError() {
  const HDErrorInfo e = state().error;
  state().error = HDErrorInfo{kSuccess, 0, 0};
  return e;
}

// Test hooks (not part of HD).
__attribute__((visibility("default"))) std::uint64_t fake_hd_frames() { return state().frames.load(); }
__attribute__((visibility("default"))) void fake_hd_last_force(double* out) { std::memcpy(out, state().force_N, sizeof state().force_N); }

}  // extern "C"
