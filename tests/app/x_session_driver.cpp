#include "tests/app/x_session_driver.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace heritage::testing {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

bool have_program(const std::string& name) { return run_command("command -v " + name + " >/dev/null 2>&1").exit_code == 0; }

namespace {
// The rest of the line after the first `prefix` in `text`, up to `stop` ("" when absent).
std::string text_after(const std::string& text, const std::string& prefix, const char* stop = " \t\n") {
  const auto at = text.find(prefix);
  if (at == std::string::npos) return "";
  const auto begin = at + prefix.size();
  const auto end = text.find_first_of(stop, begin);
  return text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}
}  // namespace

std::vector<EnrolledParticipant> init_and_enroll(const std::filesystem::path& protocol,
                                                 const std::filesystem::path& db, int count, std::string& failure) {
  failure.clear();
  std::vector<EnrolledParticipant> out;
  const std::string bin = heritage_bin().string();
  const auto init = run_command(bin + " study init --protocol " + protocol.string() + " --db " + db.string() + " 2>&1");
  if (init.exit_code != 0) {
    failure = "study init: " + init.output;
    return out;
  }
  for (int i = 0; i < count; ++i) {
    const auto e = run_command(bin + " study enroll --gender F --db " + db.string() + " 2>&1");
    EnrolledParticipant p{text_after(e.output, "participant "), text_after(e.output, "arm: mode="),
                          text_after(e.output, "order: ", "\n")};
    if (e.exit_code != 0 || p.code.empty() || p.arm.empty()) {
      failure = "study enroll: " + e.output;
      return out;
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::filesystem::path write_protocol_variant(const std::filesystem::path& source, const std::string& id,
                                             const std::filesystem::path& out,
                                             const std::function<void(nlohmann::ordered_json&)>& edit) {
  std::ifstream in(source);
  auto j = nlohmann::ordered_json::parse(in);
  j["id"] = id;
  for (auto& t : j["tasks"]) t["scene"] = (source.parent_path() / t["scene"].get<std::string>()).string();
  if (edit) edit(j);
  std::ofstream(out) << j.dump(2);
  return out;
}

void XSessionTest::SetUp() {
  HeritageTest::SetUp();
  if (!have_program("xdotool") || !have_program("Xvfb")) GTEST_SKIP() << "xdotool or Xvfb not installed";
  db_ = scratch() / "study.db";
  auto x = Xvfb::start();
  ASSERT_TRUE(x.has_value()) << "could not start Xvfb";
  x_.emplace(std::move(*x));
  xdo_.emplace(x_->display());
}

std::optional<Xvfb> Xvfb::start(int width_px, int height_px) {
  int fds[2];
  if (::pipe(fds) != 0) return std::nullopt;
  const std::string screen = std::to_string(width_px) + "x" + std::to_string(height_px) + "x24";
  const pid_t pid = ::fork();
  if (pid < 0) return std::nullopt;
  if (pid == 0) {
    ::close(fds[0]);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    const std::string fd = std::to_string(fds[1]);
    ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", screen.c_str(), "-nolisten", "tcp", "-noreset",
             static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string number;
  pollfd pfd{fds[0], POLLIN, 0};
  const auto start = Clock::now();
  while (seconds_since(start) < 10.0) {
    if (::poll(&pfd, 1, 100) > 0) {
      char c;
      const ssize_t n = ::read(fds[0], &c, 1);
      if (n <= 0) break;
      if (c == '\n') break;
      number += c;
    }
  }
  ::close(fds[0]);
  if (number.empty()) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return std::nullopt;
  }
  return Xvfb(pid, ":" + number);
}

Xvfb::~Xvfb() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
}

Process::Process(const std::vector<std::string>& argv, const std::string& display) {
  int fds[2];
  if (::pipe(fds) != 0) return;
  pid_ = ::fork();
  if (pid_ == 0) {
    ::close(fds[0]);
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::setenv("DISPLAY", display.c_str(), 1);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  fd_ = fds[0];
  reader_ = std::thread([this] {
    char buf[1024];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      std::lock_guard<std::mutex> lock(mutex_);
      if (n <= 0) {
        eof_ = true;
        if (!partial_.empty()) lines_.push_back(partial_);
        cv_.notify_all();
        return;
      }
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] == '\n') {
          lines_.push_back(partial_);
          partial_.clear();
        } else {
          partial_ += buf[i];
        }
      }
      cv_.notify_all();
    }
  });
}

Process::~Process() {
  if (!reaped_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    (void)wait_exit(10.0);
  }
  if (reader_.joinable()) reader_.join();
  if (fd_ >= 0) ::close(fd_);
}

bool Process::wait_line(const std::string& text, double timeout_s, int skip) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto found = [&] {
    int seen = 0;
    for (const auto& l : lines_)
      if (l.find(text) != std::string::npos && seen++ == skip) return true;
    return false;
  };
  return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return found() || eof_; }) && found();
}

int Process::wait_exit(double timeout_s) {
  if (reaped_) return exit_code_;
  const auto start = Clock::now();
  while (seconds_since(start) < timeout_s) {
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      exit_code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      return exit_code_;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

void Process::kill(int signal_number) {
  if (!reaped_ && pid_ > 0) ::kill(pid_, signal_number);
}

std::string Process::output() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string s;
  for (const auto& l : lines_) s += l + "\n";
  return s + partial_;
}

bool Xdo::run(const std::string& args) const {
  return run_command("DISPLAY=" + display_ + " xdotool " + args + " >/dev/null 2>&1").exit_code == 0;
}

std::string Xdo::find_window(const std::string& name, double timeout_s) const {
  const auto start = Clock::now();
  while (seconds_since(start) < timeout_s) {
    const auto r = run_command("DISPLAY=" + display_ + " xdotool search --name '" + name + "' 2>/dev/null");
    if (r.exit_code == 0 && !r.output.empty()) return r.output.substr(0, r.output.find('\n'));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return "";
}

bool Xdo::tap(const std::string& key, double hold_s) const {
  const bool ok = run("keydown " + key);
  std::this_thread::sleep_for(std::chrono::duration<double>(hold_s));
  const bool up = run("keyup " + key);
  std::this_thread::sleep_for(std::chrono::duration<double>(hold_s));
  return ok && up;
}

bool Xdo::move(const std::string& window, double x_px, double y_px) const {
  return run("mousemove --window " + window + " " + std::to_string(static_cast<int>(std::lround(x_px))) + " " +
             std::to_string(static_cast<int>(std::lround(y_px))));
}

}  // namespace heritage::testing
