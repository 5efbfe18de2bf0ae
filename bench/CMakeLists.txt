# Google Benchmark programs. Each sweeps an accuracy knob against its time
# cost (STYLE.md 13). `cmake --build --preset release --target benchmarks`
# builds them all; `heritage bench` lists and runs them.
add_custom_target(benchmarks)
# heritage_add_benchmark(NAME SOURCES... LIBS...)
function(heritage_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark benchmark::benchmark_main heritage_warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE HERITAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  add_dependencies(benchmarks ${name})
endfunction()
file(GLOB bench_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${bench_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
