// Ceres terms on a camera centre, shared by bundle adjustment and the loop closer's pose
// graph. Poses are cam_from_world as a quaternion (x y z w) and a translation.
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

}  // namespace amaius::slam
