// The latency of committing one trial (Session::end_trial: summary row,
// metrics, audit row and session advance in one transaction) against
// durability and the checkpoint policy. Knobs: synchronous=FULL (the store's
// policy: the WAL is fsynced at every commit, so a committed trial survives a
// power cut) versus NORMAL (no fsync at commit; a power cut may lose the last
// commits), the number of metrics, and where WAL checkpoints run: `quiet`
// (the store's policy: between trials, in begin_trial or the logger thread)
// versus `in_commit` (SQLite's default autocheckpoint at 1000 frames, which
// lands inside whichever commit crosses it). The goal is p99 <= 5 ms with FULL.
//
// BM_FsyncFloor is the floor every durable commit pays on this disk: one
// 24 KiB overwrite and fdatasync, timed the same way. The fsync counters come
// from this program's own fdatasync/fsync, which wrap the system calls and
// note the file of each call (the WAL, the database file = a checkpoint, or
// another file such as the folder).
//
// Run: build/h-study-rel/bench/study_bench --benchmark_filter='TrialCommit|FsyncFloor'
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/study/bench_study_setup.hpp"

namespace heritage::bench {
namespace {

// The probe behind the fdatasync/fsync wrappers below. It has to be reachable
// from a C function with a fixed signature, so it is the one static here.
struct SyncProbe {
  std::atomic<std::uint64_t> calls{0};
  std::array<std::atomic<int>, 256> fds{};  // fd of call k at [k % 256]
};
SyncProbe& sync_probe() {
  static SyncProbe probe;
  return probe;
}

void note_sync(int fd) {
  SyncProbe& p = sync_probe();
  const std::uint64_t k = p.calls.fetch_add(1, std::memory_order_relaxed);
  p.fds[k % p.fds.size()].store(fd, std::memory_order_relaxed);
}

struct SyncCounts {
  std::uint64_t wal = 0, db = 0, other = 0;
  std::uint64_t total() const { return wal + db + other; }
};

// Classifies the calls [from, to) by the file their descriptor names now.
SyncCounts classify_syncs(std::uint64_t from, std::uint64_t to) {
  SyncCounts c;
  SyncProbe& p = sync_probe();
  for (std::uint64_t k = to - std::min<std::uint64_t>(to - from, p.fds.size()); k < to; ++k) {
    char link[64], target[4096];
    std::snprintf(link, sizeof link, "/proc/self/fd/%d", p.fds[k % p.fds.size()].load(std::memory_order_relaxed));
    const ssize_t n = ::readlink(link, target, sizeof target - 1);
    const std::string name = n > 0 ? std::string(target, static_cast<size_t>(n)) : std::string();
    if (name.size() > 4 && name.compare(name.size() - 4, 4, "-wal") == 0) ++c.wal;
    else if (name.size() > 3 && name.compare(name.size() - 3, 3, ".db") == 0) ++c.db;
    else ++c.other;
  }
  return c;
}

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};
Percentiles percentiles(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))]; };
  return {at(0.50), at(0.99), v.back()};
}

void BM_TrialCommit(benchmark::State& state) {
  const bool full = state.range(0) == 2;
  const int metric_count = static_cast<int>(state.range(1));
  const bool quiet = state.range(2) == 1;
  BenchStudy study;
  study::store::OpenOptions options;
  if (!quiet) {  // SQLite's autocheckpoint: the commit that crosses 1000 frames checkpoints
    options.checkpoint_pages = 1 << 30;
    options.checkpoint_fallback_pages = 1000;
  }
  auto db = std::move(study::store::Database::open(study.db_path, options)).value();
  if (!full) CHECK(db.exec("PRAGMA synchronous = NORMAL").ok());
  std::vector<study::Metric> metrics;
  for (int i = 0; i < metric_count; ++i) metrics.push_back({"metric_" + std::to_string(i), 1.0 + i, "1"});
  std::vector<double> latencies_ms;
  SyncCounts in_commits;
  std::uint64_t worst_syncs = 0;
  int participant = 0;
  std::optional<study::Session> session;
  for (auto _ : state) {
    state.PauseTiming();
    if (!session || (session->state() != study::SessionState::task && session->state() != study::SessionState::created)) {
      study::EnrollRequest r;
      r.gender = participant++ % 2 ? 'M' : 'F';
      r.age_years = 25;
      session.emplace(std::move(study::Session::enroll(db, study.protocol, r, {common::virtual_utc(participant), "bench",
                                                                               study::seeded_code_source(1)}))
                          .value());
    }
    auto trial = session->begin_trial(common::virtual_utc(1));
    CHECK(trial.ok());
    const std::uint64_t syncs_before = sync_probe().calls.load();
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(session->end_trial(*trial, metrics, common::virtual_utc(2)).ok());
    latencies_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    state.PauseTiming();
    const SyncCounts c = classify_syncs(syncs_before, sync_probe().calls.load());
    in_commits.wal += c.wal;
    in_commits.db += c.db;
    in_commits.other += c.other;
    worst_syncs = std::max(worst_syncs, c.total());
    state.ResumeTiming();
  }
  const auto p = percentiles(latencies_ms);
  const double n = static_cast<double>(latencies_ms.size());
  const auto wal = db.wal_stats();
  state.counters["p50_ms"] = p.p50;
  state.counters["p99_ms"] = p.p99;
  state.counters["max_ms"] = p.max;
  state.counters["fsyncs_per_commit"] = static_cast<double>(in_commits.total()) / n;
  state.counters["max_fsyncs_in_a_commit"] = static_cast<double>(worst_syncs);
  state.counters["db_fsyncs_in_commits"] = static_cast<double>(in_commits.db);  // a checkpoint inside a trial commit
  state.counters["ckpt_between_trials"] = static_cast<double>(wal.quiet_checkpoints);
  state.counters["ckpt_in_commits"] = static_cast<double>(wal.commit_checkpoints);
  state.SetLabel(std::string(full ? "synchronous=FULL" : "synchronous=NORMAL") + (quiet ? " ckpt=quiet" : " ckpt=in_commit"));
}
BENCHMARK(BM_TrialCommit)
    ->ArgNames({"sync", "metrics", "quiet_ckpt"})
    ->Args({2, 3, 1})
    ->Args({2, 12, 1})
    ->Args({2, 3, 0})
    ->Args({1, 3, 1})
    ->Iterations(1000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FsyncFloor(benchmark::State& state) {
  BenchStudy study;  // the same folder and disk as the study database
  const auto path = study.dir / "floor.dat";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  CHECK(fd >= 0);
  constexpr size_t kBytes = 24 * 1024;  // about the WAL frames of one trial commit
  constexpr int kSlots = 256;
  std::vector<char> block(kBytes, 'x');
  for (int i = 0; i < kSlots; ++i) CHECK_EQ(::pwrite(fd, block.data(), kBytes, static_cast<off_t>(i) * kBytes), static_cast<ssize_t>(kBytes));
  CHECK_EQ(::fsync(fd), 0);
  std::vector<double> latencies_ms;
  int i = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    CHECK_EQ(::pwrite(fd, block.data(), kBytes, static_cast<off_t>(i++ % kSlots) * kBytes), static_cast<ssize_t>(kBytes));
    CHECK_EQ(::fdatasync(fd), 0);
    latencies_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  ::close(fd);
  const auto p = percentiles(latencies_ms);
  state.counters["p50_ms"] = p.p50;
  state.counters["p99_ms"] = p.p99;
  state.counters["max_ms"] = p.max;
  state.SetLabel("24 KiB overwrite + fdatasync");
}
BENCHMARK(BM_FsyncFloor)->Iterations(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace heritage::bench

// Wrappers over the system calls, so the benchmark can count the fsyncs that
// SQLite makes (libsqlite3 resolves fdatasync through this executable first).
extern "C" int fdatasync(int fd) {
  heritage::bench::note_sync(fd);
  return static_cast<int>(::syscall(SYS_fdatasync, fd));
}
extern "C" int fsync(int fd) {
  heritage::bench::note_sync(fd);
  return static_cast<int>(::syscall(SYS_fsync, fd));
}
