// Linked only into the test suites whose processes run Mesa's llvmpipe
// threads (render, session app). Under ctest, LeakSanitizer's exit-time check
// intermittently crashes in them ("Tracer caught signal 11") or reports two
// 56-byte blocks from an unloaded module (a GL driver or the fake libHD) after
// every test has passed. ASan and UBSan stay on; only the exit-time leak check
// is off, here and in the `heritage` processes these suites start, and it stays
// on for every other suite. __asan_default_options sets the default, so the
// asan test preset's ASAN_OPTIONS does not name detect_leaks (leaks are
// detected by default on Linux).
#include <cstdlib>
#include <string>

extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }

namespace {

struct ChildrenSkipTheLeakCheck {
  ChildrenSkipTheLeakCheck() {
    const char* options = std::getenv("ASAN_OPTIONS");
    std::string value = options ? options : "";
    value += value.empty() ? "detect_leaks=0" : ":detect_leaks=0";
    setenv("ASAN_OPTIONS", value.c_str(), 1);
  }
};
const ChildrenSkipTheLeakCheck children_skip_the_leak_check;

}  // namespace
