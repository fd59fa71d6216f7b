#pragma once
// LS_CHECK(cond) << "context";  aborts with file:line and the message when
// cond is false. For programming errors only; user errors are Status values.

#include <sstream>

namespace locstudio::internal {

class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition);
  [[noreturn]] ~CheckFailure();
  CheckFailure(const CheckFailure&) = delete;
  CheckFailure& operator=(const CheckFailure&) = delete;
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

// Lets `LS_CHECK(x) << ...` be an expression of type void.
struct Voidify {
  void operator&(std::ostream&) {}
};

}  // namespace locstudio::internal

#define LS_CHECK(condition)                        \
  (condition) ? static_cast<void>(0)               \
              : ::locstudio::internal::Voidify() & \
                    ::locstudio::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()
