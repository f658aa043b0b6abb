#include "mapping/floor_under.h"

#include <algorithm>
#include <cmath>

namespace amaius {
namespace {

constexpr double kFloorBandM = 0.05;  // a point this near the floor is on it
constexpr double kInsetM = 0.1;       // from the footprint's sides: a box's edges are rough
constexpr int kSeenMin = 10;          // floor points under it that say it is not closed

int FloorPointsUnder(const OrientedBox& box, const std::vector<Eigen::Vector3d>& points_world) {
  const double half_x = box.size_m.x() / 2 - kInsetM, half_y = box.size_m.y() / 2 - kInsetM;
  if (half_x <= 0 || half_y <= 0) return 0;
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  int under = 0;
  for (const Eigen::Vector3d& p : points_world) {
    if (std::abs(p.z()) > kFloorBandM) continue;
    const Eigen::Vector2d d = p.head<2>() - box.centre_m.head<2>();
    if (std::abs(c * d.x() + s * d.y()) < half_x && std::abs(-s * d.x() + c * d.y()) < half_y)
      ++under;
  }
  return under;
}

}  // namespace

int64_t RemoveSeenUnder(std::vector<ObjectVolume>& objects,
                        const std::vector<Eigen::Vector3d>& points_world,
                        const std::vector<std::string>& closed_base_classes) {
  return static_cast<int64_t>(std::erase_if(objects, [&](const ObjectVolume& object) {
    return std::find(closed_base_classes.begin(), closed_base_classes.end(), object.class_name) !=
               closed_base_classes.end() &&
           FloorPointsUnder(object.box, points_world) >= kSeenMin;
  }));
}

}  // namespace amaius
