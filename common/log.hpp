// An explicit diagnostics sink. There is no global logger: code that can warn
// takes a Log& from its caller (STYLE.md 6). The CLI's Log writes to stderr;
// the test fixture's Log records every message and fails the test on any
// warning it did not expect. Never used on the haptic thread, which counts
// warnings in its state instead.
#pragma once

#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace heritage::common {

enum class Severity { info, warning, error };

struct LogRecord {
  Severity severity;
  std::string text;
};

class Log {
 public:
  using Sink = std::function<void(const LogRecord&)>;

  // A Log that forwards every record to sink (called under an internal mutex,
  // so sinks need no locking of their own).
  explicit Log(Sink sink) : sink_(std::move(sink)) {}

  // A Log writing "heritage: warning: ..." lines to stderr, for the CLI.
  static Log to_stderr(Severity min_severity = Severity::warning);

  void info(std::string_view text) { emit(Severity::info, text); }
  void warning(std::string_view text) { emit(Severity::warning, text); }
  void error(std::string_view text) { emit(Severity::error, text); }

 private:
  void emit(Severity severity, std::string_view text);
  std::mutex mutex_;
  Sink sink_;
};

}  // namespace heritage::common
