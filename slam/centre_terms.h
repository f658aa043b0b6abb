// Ceres terms on a camera centre, shared by bundle adjustment and the pose graphs (the loop
// closer's, the scale graph's). Poses are cam_from_world as a quaternion (x y z w) and a
// translation.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Geometry>

#include "slam/bundle_adjustment.h"

namespace amaius::slam {

// The camera centre C = -R^T t of a pose (q, t).
template <typename T>
Eigen::Matrix<T, 3, 1> CentreOf(const T* q_xyzw, const T* t) {
  const Eigen::Quaternion<T> q(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]);
  return -(q.conjugate() * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t));
}

// A camera centre's height against a measured one, over its sigma.
struct HeightError {
  explicit HeightError(const MeasuredHeight& m)
      : measured(m.height_m), inverse_sigma(1 / m.sigma_m) {}

  template <typename T>
  bool operator()(const T* q_xyzw, const T* t, T* residual) const {
    residual[0] = (CentreOf(q_xyzw, t).z() - T(measured)) * T(inverse_sigma);
    return true;
  }

  static ceres::CostFunction* Create(const MeasuredHeight& m) {
    return new ceres::AutoDiffCostFunction<HeightError, 1, 4, 3>(new HeightError(m));
  }

  double measured, inverse_sigma;
};

// Camera centres of two poses against a measured displacement, over its sigma.
struct DisplacementError {
  DisplacementError(const MeasuredDisplacement& m)
      : measured(m.displacement_m), inverse_sigma(m.sigma_m.cwiseInverse()) {}

  template <typename T>
  bool operator()(const T* q1_xyzw, const T* t1, const T* q2_xyzw, const T* t2, T* residual) const {
    const Eigen::Matrix<T, 3, 1> c1 = CentreOf(q1_xyzw, t1), c2 = CentreOf(q2_xyzw, t2);
    for (int k = 0; k < 3; ++k)
      residual[k] = (c2[k] - c1[k] - T(measured[k])) * T(inverse_sigma[k]);
    return true;
  }

  static ceres::CostFunction* Create(const MeasuredDisplacement& m) {
    return new ceres::AutoDiffCostFunction<DisplacementError, 3, 4, 3, 4, 3>(
        new DisplacementError(m));
  }

  Eigen::Vector3d measured, inverse_sigma;
};

// The bearing of a pose's optical axis (R^T z, the third row of R) in the world's xy plane.
template <typename T>
T HeadingOf(const T* q_xyzw) {
  const Eigen::Quaternion<T> q(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]);
  const Eigen::Matrix<T, 3, 1> axis_world = q.conjugate() * Eigen::Matrix<T, 3, 1>::UnitZ();
  return atan2(axis_world.y(), axis_world.x());
}

// A camera's heading against a measured one turned by an offset (the map's heading in the
// attitude's frame, unknown to the measurement), over its sigma.
struct HeadingError {
  explicit HeadingError(const MeasuredHeading& m)
      : measured(m.heading_rad), inverse_sigma(1 / m.sigma_rad) {}

  template <typename T>
  bool operator()(const T* q_xyzw, const T* offset_rad, T* residual) const {
    const T difference = HeadingOf(q_xyzw) - T(measured) - offset_rad[0];
    residual[0] = atan2(sin(difference), cos(difference)) * T(inverse_sigma);
    return true;
  }

  static ceres::CostFunction* Create(const MeasuredHeading& m) {
    return new ceres::AutoDiffCostFunction<HeadingError, 1, 4, 1>(new HeadingError(m));
  }

  double measured, inverse_sigma;
};

}  // namespace amaius::slam
