// A frame as tracking sees it: its features, the map points they matched, and its pose.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "slam/map.h"
#include "slam/orb_extractor.h"

namespace amaius::slam {

struct TrackingFrame {
  int64_t index = 0;
  double t_s = 0;
  Features features;
  std::vector<MapPoint*> points;  // per keypoint; nullptr where unmatched
  std::vector<char> outlier;      // per keypoint, set by pose optimisation
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();

  void ResetMatches() {
    points.assign(features.size(), nullptr);
    outlier.assign(features.size(), 0);
  }
  int Matched() const {
    int n = 0;
    for (size_t i = 0; i < points.size(); ++i) n += points[i] != nullptr && !outlier[i] ? 1 : 0;
    return n;
  }
};

}  // namespace amaius::slam
