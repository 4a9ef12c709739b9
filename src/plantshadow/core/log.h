// Logging to stderr with a level, and redaction of secrets.
//
// Contract: a message that may contain a URI or a header goes through Redact()
// first; passwords never reach a log, a report or a process argument.
#pragma once

#include <string>
#include <string_view>

namespace plantshadow {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kQuiet = 4 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
void Log(LogLevel level, std::string_view message);

inline void LogDebug(std::string_view m) { Log(LogLevel::kDebug, m); }
inline void LogInfo(std::string_view m) { Log(LogLevel::kInfo, m); }
inline void LogWarning(std::string_view m) { Log(LogLevel::kWarning, m); }
inline void LogError(std::string_view m) { Log(LogLevel::kError, m); }

// Replaces the password of "scheme://user:password@host" and the value of
// "password=...", "Authorization: ..." by "***".
std::string Redact(std::string_view text);

}  // namespace plantshadow
