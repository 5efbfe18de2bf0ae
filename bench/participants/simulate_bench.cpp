// The full paper-replication study (N = 120, both tasks, 1 kHz servo ticks
// through engine::step, device, passivity, Safety, the logger and the store)
// as `heritage simulate` runs it. The knob is --jobs: worker threads trade
// CPU for wall time (the writer stays one thread, so the database is the same
// for any --jobs). Each run happens in a forked child, so the peak RSS
// reported is that run's own (wait4's ru_maxrss), not the benchmark
// process's high-water mark. Goal: <= 20 s wall with --jobs 2 on the 2-core
// CI machine.
//   wall_s                 wall time of the whole run (child fork to exit)
//   ticks                  servo ticks simulated (both tasks, all participants)
//   simulated_s            simulated time [s]
//   x_realtime             simulated_s / wall_s
//   x_realtime_per_core    x_realtime / jobs
//   cpu_s                  user + system CPU of the child
//   peak_rss_MB            the child's peak resident set
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/check.hpp"
#include "common/log.hpp"
#include "study/participants/simulate.hpp"

namespace heritage::bench {
namespace {

struct ChildReport {
  int ok = 0;
  std::uint64_t ticks = 0;
  double simulated_s = 0;
  int participants = 0;
};

double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); }

void BM_SimulatePaperReplication(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("heritage-bench-simulate-" + std::to_string(::getpid()));
  ChildReport report;
  double wall_s = 0, cpu_s = 0, peak_rss_MB = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    int fds[2];
    CHECK_EQ(::pipe(fds), 0);
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    CHECK_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      common::Log quiet([](const common::LogRecord&) {});
      study::participants::SimulateOptions o;
      o.protocol_path = std::filesystem::path(HERITAGE_SOURCE_DIR) / "protocols/paper-replication.json";
      o.db_path = dir / "study.db";
      o.jobs = jobs;
      auto r = study::participants::simulate_study(o, quiet);
      ChildReport c;
      if (r.ok()) c = {1, r->ticks, r->simulated_s, r->total_participants};
      else std::fprintf(stderr, "simulate: %s\n", r.error().message().c_str());
      const ssize_t n = ::write(fds[1], &c, sizeof c);
      ::_exit(n == static_cast<ssize_t>(sizeof c) && c.ok ? 0 : 3);
    }
    ::close(fds[1]);
    ChildReport c;
    const ssize_t n = ::read(fds[0], &c, sizeof c);
    ::close(fds[0]);
    int status = 0;
    rusage usage{};
    CHECK_EQ(::wait4(pid, &status, 0, &usage), pid);
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    CHECK_EQ(n, static_cast<ssize_t>(sizeof c));
    CHECK_EQ(c.participants, 120);
    report = c;
    cpu_s = seconds(usage.ru_utime) + seconds(usage.ru_stime);
    peak_rss_MB = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
    state.SetIterationTime(wall_s);
  }
  std::filesystem::remove_all(dir);
  state.counters["wall_s"] = wall_s;
  state.counters["ticks"] = static_cast<double>(report.ticks);
  state.counters["simulated_s"] = report.simulated_s;
  state.counters["x_realtime"] = report.simulated_s / wall_s;
  state.counters["x_realtime_per_core"] = report.simulated_s / wall_s / jobs;
  state.counters["cpu_s"] = cpu_s;
  state.counters["peak_rss_MB"] = peak_rss_MB;
}
BENCHMARK(BM_SimulatePaperReplication)->ArgName("jobs")->Arg(1)->Arg(2)->Iterations(1)->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace heritage::bench
