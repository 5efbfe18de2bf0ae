// What every fuzz target checks besides "no crash, no leak, no UBSan report":
// the promises a parser makes about its refusals (STYLE.md: bad user input is
// one line that names the file, the field and the reason). A broken promise
// aborts, so libFuzzer keeps the input as a crash artifact.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "common/result.hpp"

namespace heritage::fuzz {

// The fuzz input as text.
inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void violated(const char* promise, const std::string& detail) {
  std::fprintf(stderr, "fuzz: promise broken: %s: %s\n", promise, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

// A refusal is one printable line with a reason; `file` (when given) is the
// file it must name.
inline void expect_clean_refusal(const common::Error& e, std::string_view file = {}) {
  const std::string line = e.message();
  if (e.reason.empty()) violated("a refusal gives its reason", line);
  if (line.find_first_of("\r\n") != std::string::npos) violated("a refusal is one line", line);
  if (!file.empty() && e.file != file) violated("a refusal names the file", line);
}

// As above, and the refusal is bad input (exit code 2), not a failure.
inline void expect_bad_input(const common::Error& e, std::string_view file) {
  expect_clean_refusal(e, file);
  if (e.kind != common::ErrorKind::bad_input) violated("a bad file is bad input (exit code 2)", e.message());
}

}  // namespace heritage::fuzz
