// Logging: one spdlog logger per module sharing the sinks set by the configuration, and a rate
// limiter for errors that can repeat at frame rate.
#pragma once

#include <spdlog/spdlog.h>

#include <cstdint>
#include <memory>
#include <string>

#include "core/settings.h"
#include "core/time.h"

namespace amaius {

// Applies level and file to every module logger, present and future. Throws ConfigError when
// the log file cannot be opened.
void ConfigureLogging(const LogSettings& settings);

// The logger of a module ("video", "detect", ...), created on first use.
std::shared_ptr<spdlog::logger> ModuleLogger(const std::string& module);

// Lets one event through per interval and counts the ones it held back.
class RateLimiter {
 public:
  explicit RateLimiter(Timestamp interval) : interval_(interval) {}

  // True when the caller should log now; suppressed() then tells how many were held back
  // since the previous allowed event.
  bool Allow(Timestamp now);
  uint64_t suppressed() const { return suppressed_; }

 private:
  Timestamp interval_;
  Timestamp last_{0};
  bool any_ = false;
  uint64_t pending_ = 0;
  uint64_t suppressed_ = 0;
};

}  // namespace amaius
