// CHECK-style macros for contract violations (bugs), in the manner of pbrt's
// util/check.h. They print the operands and abort. They are never used for
// anything a user can cause (that is common::Error) and never on the haptic
// thread's per-tick path, where a bad number moves the device to a safe state.
#pragma once

#include <sstream>
#include <string>

namespace heritage::common {

[[noreturn]] void check_failed(const char* file, int line, const char* expr, const std::string& operands);

template <typename A, typename B>
std::string format_operands(const char* a_text, const A& a, const char* b_text, const B& b) {
  std::ostringstream os;
  os << a_text << " = " << a << ", " << b_text << " = " << b;
  return os.str();
}

}  // namespace heritage::common

#define HERITAGE_CHECK(cond)                                                   \
  do {                                                                         \
    if (!(cond)) ::heritage::common::check_failed(__FILE__, __LINE__, #cond, ""); \
  } while (0)

#define HERITAGE_CHECK_OP(a, op, b)                                            \
  do {                                                                         \
    const auto& heritage_check_a_ = (a);                                       \
    const auto& heritage_check_b_ = (b);                                       \
    if (!(heritage_check_a_ op heritage_check_b_))                             \
      ::heritage::common::check_failed(                                        \
          __FILE__, __LINE__, #a " " #op " " #b,                               \
          ::heritage::common::format_operands(#a, heritage_check_a_, #b, heritage_check_b_)); \
  } while (0)

#define CHECK(cond) HERITAGE_CHECK(cond)
#define CHECK_EQ(a, b) HERITAGE_CHECK_OP(a, ==, b)
#define CHECK_NE(a, b) HERITAGE_CHECK_OP(a, !=, b)
#define CHECK_LT(a, b) HERITAGE_CHECK_OP(a, <, b)
#define CHECK_LE(a, b) HERITAGE_CHECK_OP(a, <=, b)
#define CHECK_GT(a, b) HERITAGE_CHECK_OP(a, >, b)
#define CHECK_GE(a, b) HERITAGE_CHECK_OP(a, >=, b)
