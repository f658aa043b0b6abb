// A timestamped rigid pose, the unit of trajectories (ground truth, SLAM output).
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace amaius {

struct StampedPose {
  double t_s = 0;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
};

using Trajectory = std::vector<StampedPose>;

}  // namespace amaius
