// The application's message log: what the log panel lists and the status bar shows last.
// Safe to append from worker threads.
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

namespace a3d {

enum class LogLevel { kInfo, kWarning, kError };

struct LogEntry {
  std::chrono::system_clock::time_point time;
  LogLevel level;
  std::string text;
};

class AppLog {
 public:
  void add(LogLevel level, std::string text);
  void info(std::string text) { add(LogLevel::kInfo, std::move(text)); }
  void warning(std::string text) { add(LogLevel::kWarning, std::move(text)); }
  void error(std::string text) { add(LogLevel::kError, std::move(text)); }
  void clear();

  std::vector<LogEntry> entries() const;  // a copy: the panel draws while workers append
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::vector<LogEntry> entries_;
};

// "HH:MM:SS" in local time, as the log panel shows it.
std::string format_log_time(std::chrono::system_clock::time_point time);
const char* log_level_name(LogLevel level);

}  // namespace a3d
