// Test support for the session app's end-to-end tests: a private Xvfb
// server per test (so parallel tests never share a pointer or focus), the
// `heritage session run` process with its progress lines read from a pipe,
// and xdotool for the participant's mouse and keys. xdotool and Xvfb come
// from packages.txt; a test skips when they are missing.
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/store/study_store.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {

class Xvfb {
 public:
  // Starts `Xvfb -displayfd` on a free display; empty when it cannot.
  static std::optional<Xvfb> start(int width_px = 1280, int height_px = 800);
  Xvfb(Xvfb&& other) noexcept : pid_(other.pid_), display_(std::move(other.display_)) { other.pid_ = -1; }
  Xvfb& operator=(Xvfb&&) = delete;
  ~Xvfb();
  const std::string& display() const { return display_; }  // ":N"

 private:
  Xvfb(pid_t pid, std::string display) : pid_(pid), display_(std::move(display)) {}
  pid_t pid_ = -1;
  std::string display_;
};

// A child process with its stdout+stderr read line by line.
class Process {
 public:
  Process(const std::vector<std::string>& argv, const std::string& display);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  // Waits for a line containing `text` that appears after the `skip`-th such
  // line (0: the first); false on timeout or if the process ended first.
  bool wait_line(const std::string& text, double timeout_s, int skip = 0);
  // Waits for the exit; the exit code, 128 + signal, or -1 on timeout.
  int wait_exit(double timeout_s);
  void kill(int signal_number);
  std::string output() const;
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::string> lines_;
  std::string partial_;
  bool eof_ = false;
  int exit_code_ = -1;
  bool reaped_ = false;
};

// xdotool on one display.
class Xdo {
 public:
  explicit Xdo(std::string display) : display_(std::move(display)) {}
  bool run(const std::string& args) const;  // true on exit 0
  // The first window whose name matches; empty after timeout_s.
  std::string find_window(const std::string& name, double timeout_s) const;
  // A key held long enough for ImGui 1.86 (which samples key state once per frame) to see it.
  bool tap(const std::string& key, double hold_s = 0.07) const;
  bool move(const std::string& window, double x_px, double y_px) const;

 private:
  std::string display_;
};

bool have_program(const std::string& name);

// A participant as `heritage study enroll` printed them.
struct EnrolledParticipant {
  std::string code;   // P-XXXX-XXXX
  std::string arm;    // the mode level, e.g. visual_only
  std::string order;  // the within order as printed, e.g. "ceramic, embroidery"
};

// `heritage study init --protocol protocol --db db`, then `count`
// enrollments with --gender F (one stratum's blocks, so both arms appear in
// each block of two). On failure, `failure` holds the failing command's
// output and the list is what was enrolled so far.
std::vector<EnrolledParticipant> init_and_enroll(const std::filesystem::path& protocol,
                                                 const std::filesystem::path& db, int count, std::string& failure);

// `source` (a protocol under protocols/) as protocol `id`, its scene paths
// made absolute and `edit` applied, written to `out`; returns `out`.
std::filesystem::path write_protocol_variant(const std::filesystem::path& source, const std::string& id,
                                             const std::filesystem::path& out,
                                             const std::function<void(nlohmann::ordered_json&)>& edit);

// The fixture of the xdotool-driven suites: skips the test when xdotool or
// Xvfb is missing, else starts a private Xvfb with xdotool on it, and reads
// the study database at db_. A subclass's SetUp calls this one first and
// returns when it skipped or failed.
class XSessionTest : public HeritageTest {
 protected:
  void SetUp() override;
  bool set_up_failed() const { return IsSkipped() || HasFatalFailure(); }

  // The first column of the first row of a query on db_, read-only.
  template <typename T>
  T query(const std::string& sql) {
    auto db = study::store::open_study(db_, true);
    EXPECT_TRUE(db.ok());
    if (!db.ok()) return T{};
    auto q = db->prepare(sql);
    EXPECT_TRUE(q.ok()) << sql;
    if (!q.ok()) return T{};
    auto row = q->step();
    EXPECT_TRUE(row.ok() && *row) << sql;
    if (!row.ok() || !*row) return T{};
    if constexpr (std::is_same_v<T, std::string>) return q->column_text(0);
    else if constexpr (std::is_same_v<T, double>) return q->column_double(0);
    else return q->column_int(0);
  }
  std::int64_t count(const std::string& sql) { return query<std::int64_t>(sql); }

  std::filesystem::path db_;
  std::optional<Xvfb> x_;
  std::optional<Xdo> xdo_;
};

}  // namespace heritage::testing
