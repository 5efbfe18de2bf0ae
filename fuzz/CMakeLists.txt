# libFuzzer targets for every parser that reads a user's file (issue 17,
# item 5). Built only with HERITAGE_FUZZ=ON (preset `fuzz`); see README.md.
# Each target NAME is the executable build/fuzz/fuzz/fuzz_NAME, its seeds are
# fuzz/corpus/NAME/, and the ctest test fuzz.NAME runs it for
# HERITAGE_FUZZ_SECONDS through scripts/fuzz.sh.
set(HERITAGE_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs as a ctest test (CI)")

# heritage_fuzz_target(NAME SOURCE LIBS...)
function(heritage_fuzz_target name source)
  add_executable(fuzz_${name} ${source})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE heritage_warnings ${ARGN})
  target_compile_definitions(fuzz_${name} PRIVATE HERITAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME fuzz.${name} COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --run ${name} ${HERITAGE_FUZZ_SECONDS})
  set_tests_properties(fuzz.${name} PROPERTIES
    ENVIRONMENT "HERITAGE_FUZZ_BUILD=${PROJECT_BINARY_DIR}"
    TIMEOUT 300)
endfunction()

# heritage_fuzz_text_parser(NAME HEADER PARSER LIBS...): a target for a parser
# of text that returns a common::Result, called as PARSER(text, file) (text a
# std::string, file "fuzz-input"); the source is generated from
# text_parser_fuzz.cpp.in. Set HERITAGE_FUZZ_ARGS first for other arguments.
function(heritage_fuzz_text_parser name header parser)
  set(HERITAGE_FUZZ_HEADER ${header})
  set(HERITAGE_FUZZ_PARSER ${parser})
  if(NOT DEFINED HERITAGE_FUZZ_ARGS)
    set(HERITAGE_FUZZ_ARGS "text, file")
  endif()
  configure_file(text_parser_fuzz.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/${name}_fuzz.cpp @ONLY)
  heritage_fuzz_target(${name} ${CMAKE_CURRENT_BINARY_DIR}/${name}_fuzz.cpp ${ARGN})
endfunction()

heritage_fuzz_target(protocol protocol_fuzz.cpp heritage_study)
heritage_fuzz_target(scene scene_fuzz.cpp heritage_engine)
heritage_fuzz_target(csv csv_fuzz.cpp heritage_analysis)
heritage_fuzz_target(decimal decimal_fuzz.cpp heritage_analysis)
heritage_fuzz_target(study_db study_db_fuzz.cpp heritage_study)
heritage_fuzz_target(formula formula_fuzz.cpp heritage_models)
