#include "plantshadow/core/error.h"

namespace plantshadow {

const char* ToString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kParse: return "parse error";
    case ErrorCode::kIo: return "i/o error";
    case ErrorCode::kDegenerate: return "degenerate";
    case ErrorCode::kNotFound: return "not found";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kCamera: return "camera error";
    case ErrorCode::kAuth: return "authentication failed";
    case ErrorCode::kProtocol: return "protocol error";
    case ErrorCode::kInternal: return "internal error";
  }
  return "unknown error";
}

std::string Error::ToString() const { return std::string(plantshadow::ToString(code)) + ": " + message; }

Error Error::WithContext(const std::string& context) const { return Error{code, context + ": " + message}; }

void CheckFailed(const char* file, int line, const char* condition, const std::string& message) {
  std::cerr << "plantshadow: check failed at " << file << ":" << line << ": " << condition << ": " << message
            << "\n";
  std::abort();
}

}  // namespace plantshadow
