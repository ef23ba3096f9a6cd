#include "app/app_log.h"

#include <ctime>

namespace a3d {

void AppLog::add(LogLevel level, std::string text) {
  std::lock_guard lock(mutex_);
  entries_.push_back({std::chrono::system_clock::now(), level, std::move(text)});
}

void AppLog::clear() {
  std::lock_guard lock(mutex_);
  entries_.clear();
}

std::vector<LogEntry> AppLog::entries() const {
  std::lock_guard lock(mutex_);
  return entries_;
}

std::size_t AppLog::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

std::string format_log_time(std::chrono::system_clock::time_point time) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(time);
  std::tm local{};
  localtime_r(&seconds, &local);
  char text[16];
  std::strftime(text, sizeof text, "%H:%M:%S", &local);
  return text;
}

const char* log_level_name(LogLevel level) {
  switch (level) {
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kWarning:
      return "warning";
    case LogLevel::kError:
      return "error";
  }
  return "info";
}

}  // namespace a3d
