// The floor under a gravity-aligned map: RANSAC for a near-horizontal plane among the map
// points near the height the telemetry puts the floor at, refined by least squares.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace amaius {

struct FloorPlane {
  bool found = false;          // false: too few points; the prior height is used
  double a = 0, b = 0, c = 0;  // z = a x + b y + c
  int inliers = 0;
  double HeightAt(const Eigen::Vector2d& xy) const { return a * xy.x() + b * xy.y() + c; }
  double TiltDeg() const;
};

// prior_z_m: the floor height the telemetry gives (take-off from the floor: 0).
FloorPlane FitFloor(const std::vector<Eigen::Vector3d>& points_world, double prior_z_m = 0,
                    double search_m = 0.5, double inlier_m = 0.03, unsigned seed = 1);

}  // namespace amaius
