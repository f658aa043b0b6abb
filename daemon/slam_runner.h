// Runs the SLAM over a recording folder (video decoded as a live link would, telemetry in
// arrival order) or an image list, and writes its outputs. Shared by `amaius slam`, the
// benchmarks and the tests.
#pragma once

#include <filesystem>
#include <functional>
#include <vector>

#include "core/camera_profile.h"
#include "core/settings.h"
#include "core/stamped_pose.h"
#include "slam/slam.h"

namespace amaius {

struct SlamRunOptions {
  bool realtime = false;    // feed at the recorded pace instead of as fast as possible
  int64_t max_frames = -1;  // -1: all
  // Called after each tracked frame (for progress lines and logs).
  std::function<void(const Frame&, const slam::TrackResult&, const slam::Slam&)> on_frame;
};

struct SlamRun {
  slam::SlamSummary summary;
  slam::MapSnapshot snapshot;
  Trajectory keyframes, frames;
  std::vector<std::string> input_errors;  // unreadable recording rows
};

// What the SLAM holds once finished: summary, map snapshot, keyframe and frame trajectories.
// Call after Slam::Finish.
SlamRun CollectSlamRun(const slam::Slam& slam);

// The camera profile a recording names in its meta.yaml (else settings.camera.profile): its
// name or path, and the profile itself. Both throw std::runtime_error.
std::string RecordingCameraProfile(const std::filesystem::path& dir, const Settings& settings);
CameraProfile RecordingCamera(const std::filesystem::path& dir, const Settings& settings,
                              const std::filesystem::path& config_dir);

// Throws std::runtime_error on unreadable input or a frame of the wrong size.
SlamRun RunSlamOnRecording(const std::filesystem::path& dir, const Settings& settings,
                           const CameraProfile& camera, const SlamRunOptions& options);
SlamRun RunSlamOnImages(const std::filesystem::path& list, const Settings& settings,
                        const CameraProfile& camera, const SlamRunOptions& options);

// A EuRoC camera folder (mav0/cam0: data.csv, data/*.png, sensor.yaml) as an image list
// written into out_dir (returned) and its camera. Throws std::runtime_error.
std::filesystem::path WriteEurocImageList(const std::filesystem::path& cam_dir,
                                          const std::filesystem::path& out_dir);
CameraProfile LoadEurocCamera(const std::filesystem::path& cam_dir);

// trajectory_kf.txt, trajectory.txt, map.ply, scale.csv, summary.yaml. Throws std::runtime_error.
void WriteSlamOutputs(const SlamRun& run, const std::filesystem::path& out);

}  // namespace amaius
