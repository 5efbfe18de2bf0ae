#include "common/log.hpp"

#include <cstdio>

namespace heritage::common {

Log Log::to_stderr(Severity min_severity) {
  return Log([min_severity](const LogRecord& r) {
    if (r.severity < min_severity) return;
    const char* tag = r.severity == Severity::info ? "" : r.severity == Severity::warning ? "warning: " : "error: ";
    std::fprintf(stderr, "heritage: %s%s\n", tag, r.text.c_str());
  });
}

void Log::emit(Severity severity, std::string_view text) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sink_) sink_(LogRecord{severity, std::string(text)});
}

}  // namespace heritage::common
