// Two-view geometry shared by initialisation and local mapping: linear triangulation and
// the fundamental matrix between two posed cameras.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "slam/pinhole.h"

namespace amaius::slam {

// Linear (DLT) triangulation of one point seen at px1 and px2 by cameras cam1_from_world and
// cam2_from_world (Hartley & Zisserman 12.2). nullopt when the system is degenerate.
std::optional<Eigen::Vector3d> Triangulate(const Pinhole& camera, const Eigen::Vector2d& px1,
                                           const Eigen::Vector2d& px2,
                                           const Eigen::Isometry3d& cam1_from_world,
                                           const Eigen::Isometry3d& cam2_from_world);

// F with x2^T F x1 = 0 for pixels x1 in camera 1 and x2 in camera 2 (H&Z 9.2.2).
Eigen::Matrix3d FundamentalFromPoses(const Pinhole& camera,
                                     const Eigen::Isometry3d& cam1_from_world,
                                     const Eigen::Isometry3d& cam2_from_world);

// Squared distance of px2 from the epipolar line of px1.
double EpipolarDistance2(const Eigen::Matrix3d& F21, const Eigen::Vector2d& px1,
                         const Eigen::Vector2d& px2);

Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

}  // namespace amaius::slam
