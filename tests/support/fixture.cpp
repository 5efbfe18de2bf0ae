#include "tests/support/fixture.hpp"

#include <sys/wait.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace heritage::testing {

namespace {
std::filesystem::path make_scratch() {
  static std::atomic<int> counter{0};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
  for (char& c : name)
    if (c == '/') c = '_';
  auto dir = std::filesystem::temp_directory_path() /
             ("heritage-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}
}  // namespace

HeritageTest::HeritageTest()
    : log_([this](const common::LogRecord& r) { records_.push_back(r); }), scratch_(make_scratch()) {}

HeritageTest::~HeritageTest() {
  std::error_code ec;
  std::filesystem::remove_all(scratch_, ec);
}

void HeritageTest::TearDown() {
  std::vector<std::string> expected = expected_;
  for (const auto& r : records_) {
    if (r.severity == common::Severity::info) continue;
    bool matched = false;
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      if (r.text.find(*it) != std::string::npos) {
        expected.erase(it);
        matched = true;
        break;
      }
    }
    if (!matched) ADD_FAILURE() << "the code under test logged an unexpected warning: " << r.text;
  }
  for (const auto& e : expected) ADD_FAILURE() << "an expected warning was not logged: " << e;
}

std::filesystem::path source_dir() { return HERITAGE_SOURCE_DIR; }
std::filesystem::path data_dir() { return source_dir() / "tests" / "data"; }
std::filesystem::path reported_summaries() {
  return source_dir() / "protocols" / "reported" / "paper-replication.json";
}
std::filesystem::path heritage_bin() {
  if (const char* env = std::getenv("HERITAGE_BIN")) return env;
  return std::filesystem::path(HERITAGE_BINARY_DIR) / "heritage";
}

CommandResult run_command(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) result.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

}  // namespace heritage::testing
