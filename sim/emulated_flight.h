// What an emulated drone flies: the access units and telemetry of a recording folder (the
// simulator's output), or of an H.264 file with telemetry derived from a TUM trajectory of its
// camera (else hovering), looped, at the video's frame rate; or hovering on the ground.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/telemetry.h"
#include "sim/drone_telemetry.h"

namespace amaius {

class EmulatedFlight {
 public:
  EmulatedFlight() = default;
  // Throws std::runtime_error when the recording cannot be read; an empty path hovers.
  explicit EmulatedFlight(const std::filesystem::path& recording);
  // An H.264 file (.h264, .mp4...) and, when trajectory is not empty, the camera's TUM
  // trajectory (world_from_cam, z up) turned into the drone's telemetry at its rate; body_from_cam
  // from the drone's camera profile. Throws std::runtime_error naming what cannot be read.
  EmulatedFlight(const std::filesystem::path& video, const std::filesystem::path& trajectory, Drone drone,
                 const Eigen::Isometry3d& body_from_cam);

  // From a recording folder when recording is set, else from video (and trajectory), with the
  // drone's camera profile; hovering without either.
  static EmulatedFlight Load(const std::filesystem::path& recording, const std::filesystem::path& video,
                             const std::filesystem::path& trajectory, Drone drone);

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
