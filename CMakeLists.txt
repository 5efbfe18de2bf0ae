cmake_minimum_required(VERSION 3.25)
project(heritage VERSION 0.1.0 LANGUAGES C CXX)

# Heritage: experiment runner and study manager for a multi-modal craft simulator.
# One library per module (DESIGN.md); includes are rooted at the repository root.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HERITAGE_WERROR "Treat warnings as errors (CI)" OFF)
option(HERITAGE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(HERITAGE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HERITAGE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HERITAGE_WITH_ANALYSIS "Build the analysis module" ON)
option(HERITAGE_WITH_RENDER "Build the renderer (GL)" ON)
option(HERITAGE_FUZZ "Build only the parsers' libraries and their libFuzzer targets (clang; fuzz/README.md)" OFF)

include(cmake/HeritageDeps.cmake)

# Every target of ours gets the same warnings through this interface target.
add_library(heritage_warnings INTERFACE)
target_compile_options(heritage_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${HERITAGE_WERROR}>:-Werror>)
if(HERITAGE_SANITIZE)
  target_compile_options(heritage_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(heritage_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(HERITAGE_FUZZ)
  include(cmake/HeritageFuzz.cmake)
endif()

add_subdirectory(common)
add_subdirectory(engine)
if(HERITAGE_WITH_RENDER AND EXISTS ${PROJECT_SOURCE_DIR}/engine/render/CMakeLists.txt)
  add_subdirectory(engine/render)
endif()
add_subdirectory(study)
if(HERITAGE_WITH_ANALYSIS AND EXISTS ${PROJECT_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
endif()
# The interactive session app (participant window + experimenter console):
# needs the renderer. ui/ holds its ImGui screens (questionnaires, instructions).
if(TARGET heritage_render)
  foreach(sub study/app/ui study/app)
    if(EXISTS ${PROJECT_SOURCE_DIR}/${sub}/CMakeLists.txt)
      add_subdirectory(${sub})
    endif()
  endforeach()
endif()
if(HERITAGE_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
  return()  # the fuzz build has no CLI, tests or benchmarks
endif()
add_subdirectory(study/cli)

if(HERITAGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HERITAGE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
