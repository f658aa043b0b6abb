#include "mapping/floor_under.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

ObjectVolume Box(const std::string& class_name, const Eigen::Vector3d& centre_m,
                 const Eigen::Vector3d& size_m, double yaw_rad = 0) {
  ObjectVolume object;
  object.class_name = class_name;
  object.box.centre_m = centre_m;
  object.box.size_m = size_m;
  object.box.yaw_rad = yaw_rad;
  return object;
}

std::vector<std::string> Classes(const std::vector<ObjectVolume>& objects) {
  std::vector<std::string> names;
  for (const ObjectVolume& o : objects) names.push_back(o.class_name);
  return names;
}

TEST(FloorUnder, ABedWithTheFloorSeenUnderItIsNoneACouchAroundWhichItIsStays) {
  // A corridor's floor seen everywhere but under a couch at x 0.5 to 2.5, y 0 to 0.9 (its
  // points reach 5 cm under its sides, as a box's edges are rough).
  std::vector<Eigen::Vector3d> points_world;
  for (double x = -1; x <= 6; x += 0.1) {
    for (double y = 0; y <= 2.2; y += 0.1) {
      if (x > 0.55 && x < 2.45 && y < 0.85) continue;
      points_world.emplace_back(x, y, 0.01 * ((points_world.size() % 5) - 2.0));
    }
  }
  for (double x = 0.5; x <= 2.5; x += 0.05) points_world.emplace_back(x, 0.9, 0.6);  // its face
  std::vector<ObjectVolume> objects = {
      Box("couch", {1.5, 0.45, 0.425}, {2.0, 0.9, 0.85}),
      Box("bed", {4.0, 1.0, 0.4}, {1.7, 1.6, 0.8}),                      // across the free floor
      Box("dining table", {4.0, 1.8, 0.375}, {1.2, 0.7, 0.75}),          // the floor seen under it
      Box("refrigerator", {1.5, 0.45, 0.9}, {0.9, 2.0, 1.8}, M_PI / 2),  // the couch turned
  };
  EXPECT_EQ(RemoveSeenUnder(objects, points_world, {"couch", "bed", "refrigerator"}), 1);
  EXPECT_EQ(Classes(objects), (std::vector<std::string>{"couch", "dining table", "refrigerator"}));
  // Without the rule's classes, nothing goes.
  std::vector<ObjectVolume> all = {Box("bed", {4.0, 1.0, 0.4}, {1.7, 1.6, 0.8})};
  EXPECT_EQ(RemoveSeenUnder(all, points_world, {}), 0);
}

}  // namespace
}  // namespace amaius
