#include "slam/two_view_geometry.h"

#include <Eigen/Eigenvalues>

namespace amaius::slam {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

std::optional<Eigen::Vector3d> Triangulate(const Pinhole& camera, const Eigen::Vector2d& px1,
                                           const Eigen::Vector2d& px2,
                                           const Eigen::Isometry3d& cam1_from_world,
                                           const Eigen::Isometry3d& cam2_from_world) {
  const Eigen::Vector3d x1 = camera.Unproject(px1), x2 = camera.Unproject(px2);
  const Eigen::Matrix<double, 3, 4> P1 = cam1_from_world.matrix().topRows<3>();
  const Eigen::Matrix<double, 3, 4> P2 = cam2_from_world.matrix().topRows<3>();
  Eigen::Matrix4d A;
  A.row(0) = x1.x() * P1.row(2) - P1.row(0);
  A.row(1) = x1.y() * P1.row(2) - P1.row(1);
  A.row(2) = x2.x() * P2.row(2) - P2.row(0);
  A.row(3) = x2.y() * P2.row(2) - P2.row(1);
  // The null vector of A is the eigenvector of A^T A with the smallest eigenvalue; the 4x4
  // symmetric eigensolver is several times faster than an SVD.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(A.transpose() * A);
  const Eigen::Vector4d X = eigen.eigenvectors().col(0);
  if (std::abs(X.w()) < 1e-12) return std::nullopt;
  return Eigen::Vector3d(X.head<3>() / X.w());
}

Eigen::Matrix3d FundamentalFromPoses(const Pinhole& camera,
                                     const Eigen::Isometry3d& cam1_from_world,
                                     const Eigen::Isometry3d& cam2_from_world) {
  const Eigen::Isometry3d cam2_from_cam1 = cam2_from_world * cam1_from_world.inverse();
  const Eigen::Matrix3d E = Skew(cam2_from_cam1.translation()) * cam2_from_cam1.linear();
  Eigen::Matrix3d K;
  K << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1;
  const Eigen::Matrix3d K_inv = K.inverse();
  return K_inv.transpose() * E * K_inv;
}

double EpipolarDistance2(const Eigen::Matrix3d& F21, const Eigen::Vector2d& px1,
                         const Eigen::Vector2d& px2) {
  const Eigen::Vector3d line = F21 * px1.homogeneous();
  const double numerator = line.dot(px2.homogeneous());
  const double denominator = line.x() * line.x() + line.y() * line.y();
  if (denominator <= 0) return 1e12;
  return numerator * numerator / denominator;
}

}  // namespace amaius::slam
