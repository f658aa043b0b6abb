// Trajectories in the TUM RGB-D text format: "t tx ty tz qx qy qz qw" per line, the pose of
// the camera in the world (world_from_cam), '#' comments.
#pragma once

#include <filesystem>
#include <string>

#include "core/stamped_pose.h"

namespace amaius {

// Throws std::runtime_error naming the file and line of a malformed row.
Trajectory ReadTumTrajectory(const std::filesystem::path& path);

// Throws std::runtime_error when the file cannot be written completely.
void WriteTumTrajectory(const Trajectory& trajectory, const std::filesystem::path& path);

}  // namespace amaius
