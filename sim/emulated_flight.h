// What an emulated drone flies: the access units and telemetry of a recording folder (the
// simulator's output), looped, at the recording's frame rate; or hovering on the ground.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/telemetry.h"

namespace amaius {

class EmulatedFlight {
 public:
  EmulatedFlight() = default;
  // Throws std::runtime_error when the recording cannot be read; an empty path hovers.
  explicit EmulatedFlight(const std::filesystem::path& recording);

  const std::vector<std::string>& frames() const { return frames_; }
  double fps() const { return fps_; }
  // The recorded sample t_s into the flight, looped; a hovering sample without a recording.
  TelemetrySample SampleAt(double t_s) const;

 private:
  std::vector<std::string> frames_;         // access units, in order
  std::vector<TelemetrySample> telemetry_;  // t from 0
  double fps_ = 30;
};

}  // namespace amaius
