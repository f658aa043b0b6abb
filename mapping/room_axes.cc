#include "mapping/room_axes.h"

#include <algorithm>
#include <cmath>

namespace amaius {
namespace {

constexpr double kStripM = 0.05;
constexpr double kLowM = 0.1, kHighM = 2.0;  // above the floor, below most ceilings
constexpr size_t kMaxPoints = 20000;         // evenly taken from the map's
constexpr int kSteps = 180;                  // turns tried over 90 deg
constexpr double kStandsOut = 1.5;           // the best turn's sharpness over the one 45 deg off

// How sharply the points (about their centre, within reach_m of it) pile up in strips along
// the turned axes: the sum of the strips' squared counts.
double Sharpness(const std::vector<Eigen::Vector2d>& points, double reach_m, double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  std::vector<int> strips(2 * (static_cast<size_t>(reach_m / kStripM) + 1), 0);
  double sum = 0;
  for (int axis = 0; axis < 2; ++axis) {
    std::fill(strips.begin(), strips.end(), 0);
    for (const Eigen::Vector2d& p : points) {
      const double along = axis == 0 ? c * p.x() + s * p.y() : -s * p.x() + c * p.y();
      ++strips[static_cast<size_t>((along + reach_m) / kStripM)];
    }
    for (int count : strips) sum += static_cast<double>(count) * count;
  }
  return sum;
}

}  // namespace

std::optional<double> RoomYaw(const std::vector<Eigen::Vector3d>& points_world) {
  std::vector<Eigen::Vector2d> points;
  for (const Eigen::Vector3d& p : points_world) {
    if (p.z() > kLowM && p.z() < kHighM) points.push_back(p.head<2>());
  }
  if (points.size() > kMaxPoints) {
    const size_t stride = points.size() / kMaxPoints + 1;
    size_t kept = 0;
    for (size_t i = 0; i < points.size(); i += stride) points[kept++] = points[i];
    points.resize(kept);
  }
  if (points.empty()) return std::nullopt;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  double reach_m = 0;
  for (Eigen::Vector2d& p : points) {
    p -= centre;
    reach_m = std::max(reach_m, p.norm());
  }
  std::vector<double> sharpness(kSteps);
  for (int k = 0; k < kSteps; ++k)
    sharpness[static_cast<size_t>(k)] = Sharpness(points, reach_m, k * (M_PI / 2) / kSteps);
  const int best =
      static_cast<int>(std::max_element(sharpness.begin(), sharpness.end()) - sharpness.begin());
  if (sharpness[static_cast<size_t>(best)] <
      kStandsOut * sharpness[static_cast<size_t>((best + kSteps / 2) % kSteps)])
    return std::nullopt;
  return best * (M_PI / 2) / kSteps;
}

}  // namespace amaius
