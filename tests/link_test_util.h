// What the drone link tests share: waiting for a condition, a command's result awaited, and a
// folder of their own.
#pragma once

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <future>
#include <string>
#include <system_error>
#include <thread>

#include "drivers/drone_link.h"

namespace amaius {

inline bool WaitFor(const std::function<bool()>& done, double limit_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline CommandResult Await(const std::function<void(DroneLink::ResultHandler)>& send) {
  std::promise<CommandResult> result;
  send([&](const CommandResult& r) { result.set_value(r); });
  return result.get_future().get();
}

// A folder in the temp directory named for this process, removed with all it holds when the
// object goes (a static one: when the test process ends).
class ProcessTempFolder {
 public:
  explicit ProcessTempFolder(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()))) {}
  ~ProcessTempFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ProcessTempFolder(const ProcessTempFolder&) = delete;
  ProcessTempFolder& operator=(const ProcessTempFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace amaius
