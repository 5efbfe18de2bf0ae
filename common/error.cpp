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
  // One line whatever the parts echo from the user's file (a CSV cell, a JSON
  // key, a message of SQLite's): control characters are written as escapes.
  std::string line;
  line.reserve(out.size());
  for (const char c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      line += c;
    } else if (c == '\n') {
      line += "\\n";
    } else if (c == '\r') {
      line += "\\r";
    } else if (c == '\t') {
      line += "\\t";
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      line += hex;
    }
  }
  return line;
}

void check_failed(const char* file, int line, const char* expr, const std::string& operands) {
  std::fprintf(stderr, "%s:%d: CHECK failed: %s%s%s\n", file, line, expr,
               operands.empty() ? "" : " with ", operands.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace heritage::common
