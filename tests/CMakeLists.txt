# Test suites mirror the source tree. Each folder's CMakeLists.txt calls
# heritage_add_test_suite(); ctest sees every GoogleTest case separately.
include(GoogleTest)

add_library(heritage_test_support STATIC support/fixture.cpp)
target_include_directories(heritage_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_test_support PUBLIC heritage_common GTest::gtest GTest::gtest_main heritage_warnings)
target_compile_definitions(heritage_test_support PUBLIC
  HERITAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HERITAGE_BINARY_DIR="${PROJECT_BINARY_DIR}")

# heritage_add_test_suite(NAME SOURCES... LIBS...)
function(heritage_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE heritage_test_support ${ARG_LIBS})
  add_dependencies(${name} heritage)  # CLI tests run the real executable
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "HERITAGE_BIN=$<TARGET_FILE:heritage>")
endfunction()

foreach(dir layering common study analysis analysis/models engine/haptics engine/scene engine/physics engine/tasks engine/render schema app app_ui)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
