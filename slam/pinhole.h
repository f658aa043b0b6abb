// The undistorted pinhole model the SLAM works in (keypoints are undistorted once on
// extraction), with the bounds of the undistorted image.
#pragma once

#include <Eigen/Core>

#include "core/camera_profile.h"

namespace amaius::slam {

struct Pinhole {
  double fx = 1, fy = 1, cx = 0, cy = 0;
  Eigen::Vector2d min_px = Eigen::Vector2d::Zero(), max_px = Eigen::Vector2d::Zero();

  static Pinhole FromProfile(const CameraProfile& camera, const Eigen::Vector2d& min_px,
                             const Eigen::Vector2d& max_px) {
    return {camera.fx, camera.fy, camera.cx, camera.cy, min_px, max_px};
  }
  Eigen::Vector2d Project(const Eigen::Vector3d& p_cam) const {
    return {fx * p_cam.x() / p_cam.z() + cx, fy * p_cam.y() / p_cam.z() + cy};
  }
  // The ray through a pixel, on the plane z = 1.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& px) const {
    return {(px.x() - cx) / fx, (px.y() - cy) / fy, 1};
  }
  bool InImage(const Eigen::Vector2d& px) const {
    return px.x() >= min_px.x() && px.y() >= min_px.y() && px.x() < max_px.x() &&
           px.y() < max_px.y();
  }
  double focal() const { return 0.5 * (fx + fy); }
};

}  // namespace amaius::slam
