#include "mapping/room_axes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace amaius {
namespace {

// A 6 m by 4 m room's walls, turned by yaw_rad, points every 2 cm along them, and a table's worth
// of clutter in the middle.
std::vector<Eigen::Vector3d> Room(double yaw_rad) {
  const Eigen::Rotation2Dd turn(yaw_rad);
  const Eigen::Vector2d corners[] = {{0, 0}, {6, 0}, {6, 4}, {0, 4}};
  std::vector<Eigen::Vector3d> points;
  for (int w = 0; w < 4; ++w) {
    const Eigen::Vector2d a = corners[w], b = corners[(w + 1) % 4];
    const int n = static_cast<int>((b - a).norm() / 0.02);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = turn * (a + (b - a) * (static_cast<double>(i) / n));
      for (double z = 0.3; z < 1.9; z += 0.4) points.emplace_back(p.x(), p.y(), z);
    }
  }
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d p(2.5 + std::sin(7.3 * i), 2 + std::cos(3.1 * i));
    points.emplace_back(p.x(), p.y(), 0.75);
  }
  return points;
}

TEST(RoomYaw, FindsTheTurnOfTheWallsAndNoneInARoundRoom) {
  for (double degrees : {0.0, 20.0, 62.0}) {
    const auto yaw = RoomYaw(Room(degrees * M_PI / 180));
    ASSERT_TRUE(yaw) << degrees;
    EXPECT_NEAR(*yaw * 180 / M_PI, degrees, 1.0);
  }
  // Turned by 100 deg, the walls are those turned by 10.
  EXPECT_NEAR(*RoomYaw(Room(100 * M_PI / 180)) * 180 / M_PI, 10, 1.0);
  std::vector<Eigen::Vector3d> round;
  for (int i = 0; i < 2000; ++i) {
    const double a = 2 * M_PI * i / 2000;
    round.emplace_back(3 * std::cos(a), 3 * std::sin(a), 1.0);
  }
  EXPECT_FALSE(RoomYaw(round));
  EXPECT_FALSE(RoomYaw({}));
}

}  // namespace
}  // namespace amaius
