#include "drivers/recording/replayer.h"

#include <thread>

namespace amaius {

int64_t Replay(const Recording& recording, bool fast, const ReplayHandlers& handlers,
               const std::atomic<bool>* stop) {
  size_t video = 0, telemetry = 0;
  const auto& units = recording.video;
  const auto& samples = recording.telemetry;
  Timestamp first{0};
  if (!units.empty() || !samples.empty()) {
    first = units.empty() ? samples.front().t
            : samples.empty() ? units.front().t
                              : std::min(units.front().t, samples.front().t);
  }
  const auto start = std::chrono::steady_clock::now();
  int64_t emitted = 0;
  while (video < units.size() || telemetry < samples.size()) {
    if (stop != nullptr && stop->load()) break;
    // Telemetry first on equal stamps: it is never dropped downstream.
    const bool next_is_video = telemetry >= samples.size() ||
                               (video < units.size() && units[video].t < samples[telemetry].t);
    const Timestamp t = next_is_video ? units[video].t : samples[telemetry].t;
    if (!fast) std::this_thread::sleep_until(start + (t - first));
    if (next_is_video) {
      if (handlers.video) handlers.video(units[video].bytes, units[video].t);
      ++video;
    } else {
      if (handlers.telemetry) handlers.telemetry(samples[telemetry]);
      ++telemetry;
    }
    ++emitted;
  }
  return emitted;
}

}  // namespace amaius
