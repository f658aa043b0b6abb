#include "core/umeyama.h"

#include <Eigen/SVD>

namespace amaius {

std::optional<Similarity3> AlignUmeyama(const std::vector<Eigen::Vector3d>& source,
                                        const std::vector<Eigen::Vector3d>& target, bool with_scale) {
  const size_t n = source.size();
  if (n < 3 || target.size() != n) return std::nullopt;
  Eigen::Vector3d mean_source = Eigen::Vector3d::Zero(), mean_target = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    mean_source += source[i];
    mean_target += target[i];
  }
  mean_source /= static_cast<double>(n);
  mean_target /= static_cast<double>(n);

  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // Eq. 38
  double variance_source = 0;                            // Eq. 36
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d s = source[i] - mean_source;
    covariance += (target[i] - mean_target) * s.transpose();
    variance_source += s.squaredNorm();
  }
  covariance /= static_cast<double>(n);
  variance_source /= static_cast<double>(n);
  if (variance_source <= 0) return std::nullopt;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d singular = svd.singularValues();
  if (singular(1) <= 1e-12 * std::max(1.0, singular(0))) return std::nullopt;  // collinear
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();  // Eq. 39: reflections are not rotations
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) sign(2, 2) = -1;

  Similarity3 result;
  result.rotation = svd.matrixU() * sign * svd.matrixV().transpose();                 // Eq. 40
  result.scale = with_scale ? (singular.asDiagonal() * sign).trace() / variance_source : 1.0;  // Eq. 42
  result.translation = mean_target - result.scale * result.rotation * mean_source;   // Eq. 41
  return result;
}

}  // namespace amaius
