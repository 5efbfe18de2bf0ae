// The test fixture every suite derives from. It owns a common::Log that
// records everything the code under test logs, and fails the test on any
// warning or error that the test did not declare with expect_warning().
// It also gives each test a fresh scratch directory.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/log.hpp"

namespace heritage::testing {

class HeritageTest : public ::testing::Test {
 protected:
  HeritageTest();
  ~HeritageTest() override;
  void TearDown() override;

  common::Log& log() { return log_; }
  // Declares that one warning containing `substring` is expected.
  void expect_warning(std::string substring) { expected_.push_back(std::move(substring)); }
  const std::vector<common::LogRecord>& records() const { return records_; }

  // A per-test empty directory, removed after the test.
  const std::filesystem::path& scratch() const { return scratch_; }

 private:
  std::vector<common::LogRecord> records_;
  std::vector<std::string> expected_;
  common::Log log_;
  std::filesystem::path scratch_;
};

std::filesystem::path source_dir();   // the repository root
std::filesystem::path data_dir();            // tests/data: fixtures the project carries
std::filesystem::path reported_summaries();  // protocols/reported/paper-replication.json
std::filesystem::path heritage_bin(); // the built `heritage` executable

// Runs a shell command, capturing stdout+stderr; returns the exit status.
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult run_command(const std::string& command);

}  // namespace heritage::testing
