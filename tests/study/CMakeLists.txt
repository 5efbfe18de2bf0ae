# tests/study mirrors study/: one folder per module (store, protocol,
# enrollment, session, questionnaire, export, dataset), cli/ for the CLI
# tests of the study commands, support/ for the fixtures they share. All of
# them build into heritage_study_tests (ctest names are the GoogleTest names);
# participants/ has its own suite.
file(GLOB heritage_study_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp)
list(FILTER heritage_study_test_sources EXCLUDE REGEX "/tests/study/(participants|power|benchreport)/")
# Suites of their own (a binary that replaces operator new, or runs the CLI
# on a simulated study): their folders' CMakeLists.txt build them.
list(FILTER heritage_study_test_sources EXCLUDE REGEX "/(plot_trial|telemetry_export|telemetry_format|telemetry_push_allocation)_test\\.cpp$")
heritage_add_test_suite(heritage_study_tests SOURCES ${heritage_study_test_sources} LIBS heritage_study heritage_analysis heritage_study_dataset SQLite::SQLite3)
add_subdirectory(participants)
if(TARGET heritage_study_power)
  add_subdirectory(power)
endif()
add_subdirectory(logger)
add_subdirectory(export)
add_subdirectory(cli)
if(TARGET heritage_study_benchreport)
  add_subdirectory(benchreport)
endif()
# GCC 12 reports a -Wmaybe-uninitialized false positive inside libstdc++'s
# <regex> (std::function in its NFA) when ASan instruments this file.
set_source_files_properties(cli/cli_study_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
