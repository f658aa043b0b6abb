// What mapping takes from one tracked frame: the camera pose, the map points the frame sees,
// and the frame's detections. Filled from the SLAM's TrackResult, or from the simulator's
// ground truth.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/detection.h"
#include "core/observed_point.h"

namespace amaius {

struct MapObservation {
  int64_t frame_index = 0;
  double t_s = 0;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  std::vector<ObservedPoint> points;
  std::vector<Detection> detections;
};

}  // namespace amaius
