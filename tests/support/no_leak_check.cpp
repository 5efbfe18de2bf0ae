// Linked only into the test suites whose processes run Mesa's llvmpipe
// threads (render, session app). Under ctest, LeakSanitizer's exit-time
// stop-the-world tracer intermittently crashes in them ("Tracer caught signal
// 11") after every test has passed. ASan and UBSan stay on; only the exit-time
// leak check is off, and it stays on for every other suite. This sets the
// default, so ASAN_OPTIONS must not name detect_leaks (CMakePresets.json's
// asan test preset does not; leaks are detected by default on Linux).
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
