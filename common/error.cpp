#include <cstdio>
#include <cstdlib>

#include "common/check.hpp"
#include "common/result.hpp"

namespace heritage::common {

std::string Error::message() const {
  std::string out;
  if (!file.empty()) out += file;
  if (!field.empty()) {
    if (!out.empty()) out += ':';
    out += field;
  }
  if (!out.empty()) out += ": ";
  out += reason;
  return out;
}

void check_failed(const char* file, int line, const char* expr, const std::string& operands) {
  std::fprintf(stderr, "%s:%d: CHECK failed: %s%s%s\n", file, line, expr,
               operands.empty() ? "" : " with ", operands.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace heritage::common
