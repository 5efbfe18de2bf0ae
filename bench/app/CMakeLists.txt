# The interactive session app's timing, measured on the real `heritage
# session run` (needs an X display: run under xvfb-run, and xdotool).
if(TARGET heritage_app)
  heritage_add_benchmark(session_timing_bench SOURCES session_timing_bench.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(session_timing_bench PRIVATE HERITAGE_BIN="$<TARGET_FILE:heritage>")
  add_dependencies(session_timing_bench heritage)
endif()
