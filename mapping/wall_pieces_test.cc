#include "mapping/wall_pieces.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

struct Cloud {
  std::vector<Eigen::Vector3d> points_world;
  std::vector<uint64_t> ids;

  std::unordered_map<uint64_t, Eigen::Vector3d> Positions() const {
    std::unordered_map<uint64_t, Eigen::Vector3d> positions;
    for (size_t i = 0; i < ids.size(); ++i) positions.emplace(ids[i], points_world[i]);
    return positions;
  }

  // A vertical face at y = y_m, points every 5 cm, off the plane by up to 2 noise steps; the ids
  // of those within [hold_from_m, hold_to_m] along x go to `held` (the points an object holds).
  void Face(double y_m, double from_m, double to_m, double bottom_m, double top_m,
            double hold_from_m, double hold_to_m, std::vector<uint64_t>& held,
            double noise_step_m = 0.004) {
    for (double x = from_m; x <= to_m + 1e-9; x += 0.05) {
      for (double z = bottom_m; z <= top_m + 1e-9; z += 0.05) {
        const double noise_m = noise_step_m * ((ids.size() % 5) - 2.0);
        points_world.emplace_back(x, y_m + noise_m, z);
        ids.push_back(ids.size());
        if (x >= hold_from_m && x <= hold_to_m) held.push_back(ids.back());
      }
    }
  }
};

ObjectVolume Holding(const std::string& class_name, std::vector<uint64_t> point_ids) {
  ObjectVolume object;
  object.class_name = class_name;
  object.point_ids = std::move(point_ids);
  return object;
}

TEST(WallPieces, APictureOnAWallIsPartOfItAFlatFaceOrASolidBeforeItIsNot) {
  Cloud cloud;
  std::vector<uint64_t> picture, couch, chair, none;
  // A 9 m wall; a "tv" the detector saw in a patch of it, 5 to 6 m along, 0.8 to 1.9 m up.
  cloud.Face(1.2, 0, 9, 0.1, 2.4, 5, 6, picture);
  std::erase_if(picture, [&](uint64_t id) {
    const double z = cloud.points_world[id].z();
    return z < 0.8 || z > 1.9;
  });
  // A couch seen only from the front: a flat face, which goes on a little past the points its
  // object holds; a table's face in line with it beyond one end.
  cloud.Face(4.0, 2.5, 4.5, 0.1, 0.85, 2.6, 4.4, couch);
  cloud.Face(4.0, 4.9, 5.6, 0.1, 0.75, 0, 0, none);
  // A chair standing out from the wall: its front and one side.
  cloud.Face(0.6, 3.0, 3.5, 0.05, 0.9, 3.0, 3.5, chair);
  for (double y = 0.65; y <= 1.1; y += 0.05) {
    for (double z = 0.05; z <= 0.9; z += 0.05) {
      cloud.points_world.emplace_back(3.5, y, z);
      cloud.ids.push_back(cloud.ids.size());
      chair.push_back(cloud.ids.back());
    }
  }
  std::vector<ObjectVolume> objects = {Holding("couch", couch), Holding("tv", picture),
                                       Holding("chair", chair)};
  EXPECT_EQ(RemoveWallPieces(objects, cloud.points_world, cloud.Positions()), 1);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].class_name, "couch");
  EXPECT_EQ(objects[1].class_name, "chair");
  EXPECT_EQ(objects[1].id, 1);

  // The same picture where the wall's points end just past one of its sides (a corner, or an
  // untextured stretch) is kept: the wall is not seen to go on past both.
  Cloud corner;
  std::vector<uint64_t> held;
  corner.Face(1.2, 4.9, 9, 0.1, 2.4, 5, 6, held);
  std::erase_if(held, [&](uint64_t id) {
    const double z = corner.points_world[id].z();
    return z < 0.8 || z > 1.9;
  });
  std::vector<ObjectVolume> one = {Holding("tv", held)};
  EXPECT_EQ(RemoveWallPieces(one, corner.points_world, corner.Positions()), 0);
}

TEST(WallPieces, ATablesFrontBetweenTwoChairsInLineWithItIsNoPartOfAWall) {
  // A table's front seen from the room, and a chair at each of its ends, their fronts in line
  // with it: its plane goes on past both ends, on the chairs' points. Those are the chairs', not
  // a wall's; with no chairs mapped there, they would be a wall's.
  Cloud cloud;
  std::vector<uint64_t> table, west, east;
  cloud.Face(1.0, 1.2, 2.8, 0.05, 0.75, 1.2, 2.8, table);
  cloud.Face(1.0, 0.65, 1.0, 0.05, 0.9, 0.65, 1.0, west);
  cloud.Face(1.0, 3.0, 3.35, 0.05, 0.9, 3.0, 3.35, east);
  const auto boxed = [](const std::string& class_name, std::vector<uint64_t> ids,
                        const Eigen::Vector3d& centre_m, const Eigen::Vector3d& size_m) {
    ObjectVolume object = Holding(class_name, std::move(ids));
    object.box.centre_m = centre_m;
    object.box.size_m = size_m;
    return object;
  };
  std::vector<ObjectVolume> all = {
      boxed("dining table", table, {2.0, 0.7, 0.375}, {1.6, 0.6, 0.75}),
      boxed("chair", west, {0.825, 0.8, 0.45}, {0.35, 0.4, 0.9}),
      boxed("chair", east, {3.175, 0.8, 0.45}, {0.35, 0.4, 0.9})};
  std::vector<ObjectVolume> alone = {all[0]};
  EXPECT_EQ(RemoveWallPieces(all, cloud.points_world, cloud.Positions()), 0);
  EXPECT_EQ(all.size(), 3u);
  EXPECT_EQ(RemoveWallPieces(alone, cloud.points_world, cloud.Positions()), 1);
}

TEST(WallPieces, APictureOnAWallMappedSomeCentimetresThickIsStillPartOfIt) {
  // Where the map's scale drifted, a wall's points lie up to 5 cm off its plane (3.5 cm rms).
  Cloud cloud;
  std::vector<uint64_t> picture;
  cloud.Face(0.0, 0, 9, 0.1, 2.4, 4.5, 5.0, picture, 0.025);
  std::erase_if(picture, [&](uint64_t id) { return cloud.points_world[id].z() < 0.7; });
  std::vector<ObjectVolume> objects = {Holding("umbrella", picture)};
  EXPECT_EQ(RemoveWallPieces(objects, cloud.points_world, cloud.Positions()), 1);
}

}  // namespace
}  // namespace amaius
