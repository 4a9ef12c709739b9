#include "plantshadow/core/log.h"

#include <atomic>
#include <iostream>
#include <mutex>
#include <regex>

namespace plantshadow {
namespace {

std::atomic<LogLevel> g_level{LogLevel::kInfo};
std::mutex g_mutex;

const char* Prefix(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarning: return "warning";
    case LogLevel::kError: return "error";
    case LogLevel::kQuiet: return "";
  }
  return "";
}

}  // namespace

void SetLogLevel(LogLevel level) { g_level = level; }
LogLevel GetLogLevel() { return g_level; }

void Log(LogLevel level, std::string_view message) {
  if (level < g_level.load() || level == LogLevel::kQuiet) return;
  const std::string safe = Redact(message);
  std::lock_guard<std::mutex> lock(g_mutex);
  std::cerr << "plantshadow " << Prefix(level) << ": " << safe << "\n";
}

std::string Redact(std::string_view text) {
  static const std::regex kUserInfo(R"(([A-Za-z][A-Za-z0-9+.-]*://[^:/@\s]+):[^@\s]*@)");
  static const std::regex kKeyValue(R"((password|passwd|pwd|Password)=[^&\s]*)");
  static const std::regex kAuthHeader(R"((Authorization:\s*)[^\r\n]*)", std::regex::icase);
  std::string out(text);
  out = std::regex_replace(out, kUserInfo, "$1:***@");
  out = std::regex_replace(out, kKeyValue, "$1=***");
  out = std::regex_replace(out, kAuthHeader, "$1***");
  return out;
}

}  // namespace plantshadow
