#include "mapping/floor_plane.h"

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace amaius {

double FloorPlane::TiltDeg() const { return std::atan(std::hypot(a, b)) * 180 / M_PI; }

FloorPlane FitFloor(const std::vector<Eigen::Vector3d>& points_world, double prior_z_m,
                    double search_m, double inlier_m, unsigned seed) {
  constexpr int kIterations = 300;
  constexpr double kMaxTiltCos = 0.9986;  // 3 deg: the map is gravity-aligned
  constexpr int kMinPoints = 30;
  FloorPlane plane;
  plane.c = prior_z_m;
  std::vector<Eigen::Vector3d> low;
  for (const Eigen::Vector3d& p : points_world) {
    if (std::abs(p.z() - prior_z_m) <= search_m) low.push_back(p);
  }
  if (static_cast<int>(low.size()) < kMinPoints) return plane;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, low.size() - 1);
  int best_count = 0;
  Eigen::Vector3d best_normal = Eigen::Vector3d::UnitZ();
  double best_d = -prior_z_m;
  for (int it = 0; it < kIterations; ++it) {
    const Eigen::Vector3d& p0 = low[pick(rng)];
    Eigen::Vector3d n = (low[pick(rng)] - p0).cross(low[pick(rng)] - p0);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.z() < 0) n = -n;
    if (n.z() < kMaxTiltCos) continue;
    const double d = -n.dot(p0);
    int count = 0;
    for (const Eigen::Vector3d& p : low) count += std::abs(n.dot(p) + d) <= inlier_m ? 1 : 0;
    // Among planes as well supported, the lowest: a table top is not the floor.
    if (count > best_count || (count == best_count && -d < -best_d)) {
      best_count = count;
      best_normal = n;
      best_d = d;
    }
  }
  if (best_count < kMinPoints) return plane;
  Eigen::MatrixXd A(best_count, 3);
  Eigen::VectorXd z(best_count);
  int row = 0;
  for (const Eigen::Vector3d& p : low) {
    if (std::abs(best_normal.dot(p) + best_d) > inlier_m) continue;
    A.row(row) << p.x(), p.y(), 1;
    z[row++] = p.z();
  }
  const Eigen::Vector3d abc = A.colPivHouseholderQr().solve(z);
  plane.found = true;
  plane.a = abc[0];
  plane.b = abc[1];
  plane.c = abc[2];
  plane.inliers = best_count;
  return plane;
}

}  // namespace amaius
