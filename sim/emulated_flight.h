// What an emulated drone flies: the access units and telemetry of a recording folder (the
// simulator's output), or of an H.264 file with telemetry derived from a TUM trajectory of its
// camera (else hovering), looped, at the video's frame rate; or hovering on the ground.
//
// The flight's clock starts with its first frame: an emulator starts it when its video stream
// starts, and sends each telemetry sample when that clock reaches the sample's stamp, as a drone
// sends what it has just measured. Were the samples sent ahead of the frames they go with, the
// telemetry's motion would lead the video's, which a survey reads as a scale error.
#pragma once

#include <Eigen/Geometry>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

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
  // The newest sample stamped at or before t_s into the flight, looped with the video; the first
  // one before the flight starts (t_s < 0); a hovering sample without a recording.
  TelemetrySample SampleAt(double t_s) const;
  // The stamp of the first sample after t_s on the flight's clock (looped); nullopt without a
  // recording, whose drone sends at its own rate.
  std::optional<double> NextSampleDue(double t_s) const;

  // An emulator's view of the clock: seconds since its video stream started, -1 while it does not
  // stream; and when to send the sample after the one sent at flight_s: at that sample's stamp
  // while the video streams, else period_s after now.
  static double SecondsInto(bool streaming, std::chrono::steady_clock::time_point stream_start);
  std::chrono::steady_clock::time_point NextSendTime(
      bool streaming, std::chrono::steady_clock::time_point stream_start, double flight_s,
      double period_s) const;

 private:
  double LoopS() const;
  std::vector<std::string> frames_;         // access units, in order
  std::vector<TelemetrySample> telemetry_;  // t on the flight's clock
  double fps_ = 30;
};

}  // namespace amaius
