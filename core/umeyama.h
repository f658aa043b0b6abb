// Least-squares similarity (or rigid) transform between corresponding point sets:
// S. Umeyama, "Least-squares estimation of transformation parameters between two point
// patterns", IEEE PAMI 13(4), 1991.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace amaius {

struct Similarity3 {
  double scale = 1;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }
};

// The transform T minimising sum |target_i - T * source_i|^2 (Umeyama Eq. 40-42); with
// with_scale false the scale is fixed at 1. nullopt with fewer than 3 points or a degenerate
// (collinear) configuration.
std::optional<Similarity3> AlignUmeyama(const std::vector<Eigen::Vector3d>& source,
                                        const std::vector<Eigen::Vector3d>& target, bool with_scale);

}  // namespace amaius
