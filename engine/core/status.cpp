#include "engine/core/status.h"

namespace locstudio {

const char* StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kInvalidArgument: return "invalid argument";
    case StatusCode::kParseError: return "parse error";
    case StatusCode::kNotFound: return "not found";
    case StatusCode::kUnreadable: return "cannot read input";
    case StatusCode::kDataError: return "data error";
    case StatusCode::kIoError: return "i/o error";
    case StatusCode::kUnsupported: return "unsupported";
    case StatusCode::kCancelled: return "cancelled";
    case StatusCode::kInternal: return "internal error";
  }
  return "unknown";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(StatusCodeName(code_)) + ": " + message_;
}

Status ParseError(const std::string& file, long line, const std::string& what) {
  // Appended piece by piece: `":" + std::to_string(line)` trips GCC 12's
  // -Wrestrict false positive at -O3 (GCC bug 105329).
  std::string where = file;
  if (line > 0) {
    where += ':';
    where += std::to_string(line);
  }
  where += ": ";
  where += what;
  return {StatusCode::kParseError, std::move(where)};
}

}  // namespace locstudio
