// The one recoverable-error channel of the code base: an expected-style
// Result<T> holding either a value or an Error that names the file, the field
// and the reason (pbrt's Error(const FileLoc*), LLVM's Expected<T>). Anything
// a user can cause returns one of these; contract violations use CHECK instead.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "common/check.hpp"

namespace heritage::common {

enum class ErrorKind {
  bad_input,  // the user's file, flag or value is wrong: CLI exit code 2
  failure,    // anything else (I/O, locked database, missing device): exit code 1
};

struct Error {
  ErrorKind kind = ErrorKind::failure;
  std::string file;    // the file (or "--flag") the problem is in; may be empty
  std::string field;   // JSON pointer, column or line within the file; may be empty
  std::string reason;  // one human sentence, no trailing newline

  // "file:field: reason", eliding empty parts; the one line the CLI prints.
  std::string message() const;
  int exit_code() const { return kind == ErrorKind::bad_input ? 2 : 1; }
};

inline Error bad_input(std::string file, std::string field, std::string reason) {
  return Error{ErrorKind::bad_input, std::move(file), std::move(field), std::move(reason)};
}
inline Error failure(std::string file, std::string field, std::string reason) {
  return Error{ErrorKind::failure, std::move(file), std::move(field), std::move(reason)};
}

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}
  Result(Error error) : v_(std::in_place_index<1>, std::move(error)) {}

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { CHECK(ok()); return std::get<0>(v_); }
  const T& value() const& { CHECK(ok()); return std::get<0>(v_); }
  T&& value() && { CHECK(ok()); return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { CHECK(!ok()); return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result<void>: success, or an Error.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}
  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { CHECK(!ok()); return *error_; }

 private:
  std::optional<Error> error_;
};

}  // namespace heritage::common

// Propagates an error from an expression yielding a Result or Status.
#define HERITAGE_TRY(expr)                         \
  do {                                             \
    auto&& heritage_try_ = (expr);                 \
    if (!heritage_try_.ok()) return heritage_try_.error(); \
  } while (0)
