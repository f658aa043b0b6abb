// What the drone link tests share: waiting for a condition, and a command's result awaited.
#pragma once

#include <chrono>
#include <functional>
#include <future>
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

}  // namespace amaius
