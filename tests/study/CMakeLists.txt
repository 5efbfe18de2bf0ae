file(GLOB heritage_study_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
heritage_add_test_suite(heritage_study_tests SOURCES ${heritage_study_test_sources} LIBS heritage_study heritage_analysis heritage_study_dataset SQLite::SQLite3)
add_subdirectory(participants)
add_subdirectory(logger)
add_subdirectory(export)
add_subdirectory(cli)
# GCC 12 reports a -Wmaybe-uninitialized false positive inside libstdc++'s
# <regex> (std::function in its NFA) when ASan instruments this file.
set_source_files_properties(cli_study_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
