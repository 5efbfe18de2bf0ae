# The libFuzzer build (HERITAGE_FUZZ=ON, preset `fuzz`; see fuzz/README.md).
# Every object of ours gets coverage instrumentation plus ASan and UBSan
# (through heritage_warnings, which every target links); only the fuzz
# executables link libFuzzer's runtime and main(). Clang only: GCC has no
# libFuzzer.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HERITAGE_FUZZ needs clang (libFuzzer); configure with `cmake --preset fuzz`")
endif()
set(HERITAGE_FUZZ_SANITIZERS "address,undefined")
target_compile_options(heritage_warnings INTERFACE
  -fsanitize=fuzzer-no-link,${HERITAGE_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_link_options(heritage_warnings INTERFACE -fsanitize=${HERITAGE_FUZZ_SANITIZERS})
