// Typed errors for expected trouble (bad input, hardware, degenerate data) and
// a check macro for broken preconditions (bugs).
//
// Contract: functions that can fail because of their input return Result<T>;
// the Error carries a code for programs and a message for a plant engineer that
// names the file, line, field or element at fault and what was expected.
// PS_CHECK is for invariants the caller controls: it aborts with file:line.
#pragma once

#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace plantshadow {

enum class ErrorCode {
  kInvalidArgument,  // a value out of range, NaN, wrong unit
  kParse,            // a file that does not follow its format
  kIo,               // a file or socket that cannot be read or written
  kDegenerate,       // geometry that does not determine a solution
  kNotFound,         // a tag, landmark, facility or scenario that is missing
  kTimeout,          // a camera or server that did not answer in time
  kCamera,           // a camera that refused a command or answered an error
  kAuth,             // wrong or missing credentials
  kProtocol,         // a peer that spoke the protocol wrongly
  kInternal,         // a failure of our own that is not the caller's fault
};

const char* ToString(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;

  // "degenerate: landmarks L1, L2, L3 are collinear"
  std::string ToString() const;
  // The same error with "context: " put before the message.
  Error WithContext(const std::string& context) const;
};

inline Error MakeError(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

// A value or an Error. Small on purpose: value(), error(), ok(), operator bool.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}   // NOLINT(google-explicit-constructor)
  Result(Error error) : data_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return data_.index() == 0; }
  explicit operator bool() const { return ok(); }

  const T& value() const& { CheckOk(); return std::get<0>(data_); }
  T& value() & { CheckOk(); return std::get<0>(data_); }
  T&& value() && { CheckOk(); return std::get<0>(std::move(data_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  const Error& error() const {
    if (ok()) {
      std::cerr << "plantshadow: Result::error() called on a value\n";
      std::abort();
    }
    return std::get<1>(data_);
  }

 private:
  void CheckOk() const {
    if (!ok()) {
      std::cerr << "plantshadow: Result::value() called on error: " << std::get<1>(data_).ToString() << "\n";
      std::abort();
    }
  }
  std::variant<T, Error> data_;
};

// Success or an Error.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  static Status Ok() { return {}; }

  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const {
    if (!error_) {
      std::cerr << "plantshadow: Status::error() called on success\n";
      std::abort();
    }
    return *error_;
  }

 private:
  std::optional<Error> error_;
};

[[noreturn]] void CheckFailed(const char* file, int line, const char* condition, const std::string& message);

}  // namespace plantshadow

// Precondition check: a failure is a bug in the caller, never bad user input.
#define PS_CHECK(condition, message)                                              \
  do {                                                                            \
    if (!(condition)) ::plantshadow::CheckFailed(__FILE__, __LINE__, #condition, (message)); \
  } while (false)

// Returns the error of a Status or Result expression from the current function.
#define PS_RETURN_IF_ERROR(expr)                     \
  do {                                               \
    auto&& ps_status_ = (expr);                      \
    if (!ps_status_.ok()) return ps_status_.error(); \
  } while (false)
