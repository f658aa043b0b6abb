#include "sim/emulated_flight.h"

#include <algorithm>
#include <cmath>

#include "drivers/recording/recording.h"

namespace amaius {

EmulatedFlight::EmulatedFlight(const std::filesystem::path& recording_dir) {
  if (recording_dir.empty()) return;
  Recording recording = ReadRecording(recording_dir);
  for (RecordedUnit& unit : recording.video)
    frames_.emplace_back(unit.bytes.begin(), unit.bytes.end());
  if (recording.video.size() > 1 && recording.video.back().t > recording.video.front().t) {
    fps_ = static_cast<double>(recording.video.size() - 1) /
           ToSeconds(recording.video.back().t - recording.video.front().t);
  }
  const Timestamp start =
      recording.telemetry.empty() ? Timestamp{0} : recording.telemetry.front().t;
  for (TelemetrySample& sample : recording.telemetry) sample.t -= start;
  telemetry_ = std::move(recording.telemetry);
}

TelemetrySample EmulatedFlight::SampleAt(double t_s) const {
  if (telemetry_.empty()) {
    TelemetrySample hovering;
    hovering.battery_percent = 87;
    hovering.flying_state = FlyingState::kLanded;
    return hovering;
  }
  const double span = std::max(ToSeconds(telemetry_.back().t), 0.1);
  const double at = std::fmod(t_s, span);
  const auto it = std::lower_bound(
      telemetry_.begin(), telemetry_.end(), at,
      [](const TelemetrySample& s, double value) { return ToSeconds(s.t) < value; });
  return it == telemetry_.end() ? telemetry_.back() : *it;
}

}  // namespace amaius
