// Re-emits a recording's telemetry and video in arrival order with their original stamps, at
// the original pace (sleeping between events) or as fast as possible.
#pragma once

#include <atomic>
#include <functional>
#include <span>

#include "drivers/recording/recording.h"

namespace amaius {

struct ReplayHandlers {
  std::function<void(const TelemetrySample&)> telemetry;
  std::function<void(std::span<const uint8_t>, Timestamp)> video;
};

// Returns the number of events emitted; stop, when given, ends the replay early.
int64_t Replay(const Recording& recording, bool fast, const ReplayHandlers& handlers,
               const std::atomic<bool>* stop = nullptr);

}  // namespace amaius
