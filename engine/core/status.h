#pragma once
// Status / Expected<T>: every failure a user can cause (a bad file, a bad
// parameter) is a value, never an exception across a module API.
// Programming errors use LS_CHECK (engine/core/check.h) instead.

#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "engine/core/check.h"

namespace locstudio {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // a parameter or option is wrong
  kParseError,       // a file's content is malformed
  kNotFound,         // a file or key does not exist
  kUnreadable,       // an input exists but cannot be read: not a regular file, no permission, too large
  kDataError,        // the inputs are well-formed but cannot give what was asked (too few poses, no overlap)
  kIoError,          // writing an output failed
  kUnsupported,      // valid input we do not handle
  kCancelled,        // the caller's CancelToken fired
  kInternal,
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "parse error: intel.log:12: expected a number for FLASER range 3, got 'x'"
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status Unreadable(std::string m) { return {StatusCode::kUnreadable, std::move(m)}; }
inline Status DataError(std::string m) { return {StatusCode::kDataError, std::move(m)}; }
inline Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
inline Status Unsupported(std::string m) { return {StatusCode::kUnsupported, std::move(m)}; }
inline Status Cancelled(std::string m = "cancelled") { return {StatusCode::kCancelled, std::move(m)}; }

// A parse error that names the file, the (1-based) line, and what was expected.
// line <= 0 leaves the line out.
Status ParseError(const std::string& file, long line, const std::string& what);

template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}        // NOLINT(google-explicit-constructor)
  Expected(Status status) : data_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    LS_CHECK(!std::get<Status>(data_).ok()) << "Expected constructed from an OK status";
  }

  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }

  const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(data_);
  }

  T& value() & {
    LS_CHECK(ok()) << "value() of failed Expected: " << status().ToString();
    return std::get<T>(data_);
  }
  const T& value() const& {
    LS_CHECK(ok()) << "value() of failed Expected: " << status().ToString();
    return std::get<T>(data_);
  }
  T&& value() && {
    LS_CHECK(ok()) << "value() of failed Expected: " << status().ToString();
    return std::get<T>(std::move(data_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace locstudio

// Returns the status from the enclosing function when it is not OK.
#define LS_RETURN_IF_ERROR(expr)             \
  do {                                       \
    ::locstudio::Status ls_status_ = (expr); \
    if (!ls_status_.ok()) return ls_status_; \
  } while (false)

#define LS_CONCAT_INNER(a, b) a##b
#define LS_CONCAT(a, b) LS_CONCAT_INNER(a, b)
// LS_ASSIGN_OR_RETURN(auto log, ReadCarmenLog(path));
#define LS_ASSIGN_OR_RETURN(lhs, expr) LS_ASSIGN_OR_RETURN_IMPL(LS_CONCAT(ls_expected_, __LINE__), lhs, expr)
#define LS_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                             \
  if (!tmp.ok()) return tmp.status();            \
  lhs = std::move(tmp).value()
