#include "core/logging.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <mutex>
#include <vector>

#include "core/config_reader.h"

namespace amaius {
namespace {

struct LogState {
  std::mutex mutex;
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  spdlog::level::level_enum level = spdlog::level::info;
};

LogState& State() {
  static LogState state;
  return state;
}

}  // namespace

void ConfigureLogging(const LogSettings& settings) {
  LogState& state = State();
  std::lock_guard lock(state.mutex);
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (!settings.file.empty()) {
    try {
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(settings.file));
    } catch (const spdlog::spdlog_ex& e) {
      throw ConfigError("log.file: cannot open '" + settings.file + "': " + e.what());
    }
  }
  state.sinks = std::move(sinks);
  state.level = spdlog::level::from_str(settings.level);
  spdlog::apply_all([&](const std::shared_ptr<spdlog::logger>& logger) {
    logger->sinks() = state.sinks;
    logger->set_level(state.level);
  });
}

std::shared_ptr<spdlog::logger> ModuleLogger(const std::string& module) {
  LogState& state = State();
  std::lock_guard lock(state.mutex);
  if (auto logger = spdlog::get(module)) return logger;
  auto logger = std::make_shared<spdlog::logger>(module, state.sinks.begin(), state.sinks.end());
  logger->set_level(state.level);
  logger->flush_on(spdlog::level::warn);
  spdlog::register_logger(logger);
  return logger;
}

bool RateLimiter::Allow(Timestamp now) {
  if (any_ && now - last_ < interval_) {
    ++pending_;
    return false;
  }
  any_ = true;
  last_ = now;
  suppressed_ = pending_;
  pending_ = 0;
  return true;
}

}  // namespace amaius
