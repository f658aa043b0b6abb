// Mapping's pieces on synthetic input with known answers.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <numeric>
#include <opencv2/imgcodecs.hpp>

#include "mapping/accessibility.h"
#include "mapping/footprint_votes.h"
#include "mapping/map_exports.h"
#include "mapping/object_map.h"
#include "mapping/occupancy_grid.h"
#include "mapping/refinement.h"
#include "mapping/survey_mapper.h"
#include "mapping/volume_builder.h"

namespace amaius {
namespace {

const CameraProfile kCamera{
    "test", 960, 720, 900, 900, 480, 360, {}, Eigen::Isometry3d::Identity()};

// A camera at (0, 0, 1) looking along the world x axis (OpenCV axes: x right, y down).
Eigen::Isometry3d LookingAlongX() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  pose.translation() = Eigen::Vector3d(0, 0, 1);
  return pose;
}

ObservedPoint Seen(uint64_t id, const Eigen::Vector3d& world,
                   const Eigen::Isometry3d& world_from_cam) {
  const Eigen::Vector3d c = world_from_cam.inverse() * world;
  return {id,
          world,
          {kCamera.fx * c.x() / c.z() + kCamera.cx, kCamera.fy * c.y() / c.z() + kCamera.cy}};
}

Detection Box(const std::string& name, const cv::Rect2f& box) {
  Detection d;
  d.class_name = name;
  d.confidence = 0.8f;
  d.box_px = box;
  return d;
}

ObjectVolume Volume(const std::string& name, const Eigen::Vector3d& centre,
                    const Eigen::Vector3d& size, std::vector<uint64_t> points = {}) {
  ObjectVolume v;
  v.class_name = name;
  v.confidence = 0.8;
  v.box.centre_m = centre;
  v.box.size_m = size;
  v.point_ids = std::move(points);
  return v;
}

// A raw volume as its camera, heading camera_heading_deg, saw it: it faces the camera (its yaw is
// the heading less 90 deg).
ObjectVolume SeenFrom(ObjectVolume volume, double camera_heading_deg) {
  volume.box.yaw_rad = (camera_heading_deg - 90) * M_PI / 180;
  return volume;
}

// The classes of the objects the map reports, each followed by ';'.
std::string ReportedClasses(const ObjectMap& map) {
  std::string names;
  for (const ObjectVolume& o : map.Objects({}).objects) names += o.class_name + ";";
  return names;
}

// The objects the map reports with these map points: each one's class, centre along the world
// axis (0: x, 1: y) and thinnest side, each followed by ';'.
std::string CentresAndDepths(const ObjectMap& map, const std::vector<Eigen::Vector3d>& points,
                             int axis) {
  std::unordered_map<uint64_t, Eigen::Vector3d> positions;
  for (size_t i = 0; i < points.size(); ++i) positions[i] = points[i];
  std::string found;
  for (const ObjectVolume& o :
       map.Objects({}, {.points_world = &points, .positions = &positions}).objects) {
    found += fmt::format("{} {:.2f} {:.2f};", o.class_name, o.box.centre_m(axis),
                         o.box.size_m.head<2>().minCoeff());
  }
  return found;
}

// The volumes a fresh builder makes of one frame, and its counts.
std::vector<ObjectVolume> BuildVolumes(const MapObservation& observation,
                                       const MappingSettings& settings,
                                       VolumeStats* stats = nullptr) {
  VolumeBuilder builder(kCamera, settings);
  std::vector<ObjectVolume> volumes;
  builder.Build(observation, volumes);
  if (stats) *stats = builder.stats();
  return volumes;
}

TEST(VolumeBuilder, LiftsTheBoxAtTheNearPointsDepthAndCountsBoxesWithoutPoints) {
  const Eigen::Isometry3d pose = LookingAlongX();
  MapObservation observation;
  observation.world_from_cam = pose;
  // The front of a 0.6 m wide, 0.6 m high object at 3 m, and a wall behind it at 5 m.
  uint64_t id = 0;
  for (double y = -0.25; y <= 0.25; y += 0.05) {
    for (double z = 0.75; z <= 1.25; z += 0.05)
      observation.points.push_back(Seen(id++, {3.0, y, z}, pose));
  }
  for (double y = -0.25; y <= 0.25; y += 0.1)
    observation.points.push_back(Seen(id++, {5.0, y, 1.0}, pose));
  // The box of x in [-0.3, 0.3], z in [0.7, 1.3] at 3 m: pixels 480 -/+ 90, 360 -/+ 90.
  observation.detections = {Box("chair", {390, 270, 180, 180}), Box("chair", {10, 10, 50, 50})};
  MappingSettings settings;
  VolumeStats stats;
  std::vector<ObjectVolume> volumes = BuildVolumes(observation, settings, &stats);
  ASSERT_EQ(volumes.size(), 1u);
  EXPECT_EQ(stats.without_points, 1);
  const OrientedBox& box = volumes[0].box;
  const double depth = (0.6 + 0.6) / 2;  // the paper's rule
  EXPECT_NEAR(box.centre_m.x(), 3.0 + depth / 2, 0.02);
  EXPECT_NEAR(box.size_m.x(), 0.6, 0.02);  // across the view
  EXPECT_NEAR(box.size_m.y(), depth, 0.02);
  EXPECT_NEAR(box.size_m.z(), 0.6, 0.02);
  EXPECT_NEAR(box.centre_m.z(), 1.0, 0.02);
  EXPECT_FALSE(volumes[0].point_ids.empty());
  settings.front_depth = "closest";
  settings.rear_depth = "spread";
  volumes = BuildVolumes(observation, settings);
  ASSERT_EQ(volumes.size(), 1u);
  EXPECT_NEAR(volumes[0].box.centre_m.x() - volumes[0].box.size_m.y() / 2, 3.0, 0.02);
}

TEST(VolumeBuilder, ANearerObjectsPointsDoNotPullAFartherOnesFrontForward) {
  const Eigen::Isometry3d pose = LookingAlongX();
  MapObservation observation;
  observation.world_from_cam = pose;
  // A chair's front at 2 m (y in [0, 0.5]) standing before a table's front at 3.5 m
  // (y in [-0.5, 0.5]): the table's box holds the chair and the table's uncovered half.
  uint64_t id = 0;
  for (double y = 0.0; y <= 0.5; y += 0.05) {
    for (double z = 0.6; z <= 1.2; z += 0.05)
      observation.points.push_back(Seen(id++, {2.0, y, z}, pose));
  }
  for (double y = -0.5; y < 0.0; y += 0.05) {
    for (double z = 0.6; z <= 1.2; z += 0.05)
      observation.points.push_back(Seen(id++, {3.5, y, z}, pose));
  }
  // World y maps to -u: y in [0, 0.5] at 2 m is u in [255, 480]; y in [-0.5, 0.5] at 3.5 m
  // is u in [351, 609].
  observation.detections = {Box("dining table", {345, 280, 270, 160}),
                            Box("chair", {250, 200, 235, 320})};
  const auto front_of = [&](const std::vector<ObjectVolume>& volumes, const std::string& name) {
    for (const ObjectVolume& v : volumes) {
      if (v.class_name == name) return v.box.centre_m.x() - v.box.size_m.y() / 2;
    }
    return -1.0;
  };
  std::vector<ObjectVolume> volumes = BuildVolumes(observation, {});
  ASSERT_EQ(volumes.size(), 2u);
  EXPECT_EQ(volumes[0].class_name, "dining table");  // in the detections' order
  EXPECT_NEAR(front_of(volumes, "chair"), 2.0, 0.02);
  EXPECT_NEAR(front_of(volumes, "dining table"), 3.5, 0.02);
  // Without the chair's detection, its points are the table's nearest.
  observation.detections.pop_back();
  volumes = BuildVolumes(observation, {});
  ASSERT_EQ(volumes.size(), 1u);
  EXPECT_NEAR(front_of(volumes, "dining table"), 2.0, 0.05);
}

TEST(VolumeBuilder, ABoxOfPointsOnTheFloorIsAPatternNotAnObstacle) {
  const Eigen::Isometry3d pose = LookingAlongX();  // at 1 m above the floor (z = 0)
  MapObservation observation;
  observation.world_from_cam = pose;
  // Floor points from 2 to 4 m ahead, and a 0.4 m high box on the floor at 3 m beside them.
  uint64_t id = 0;
  for (double x = 2.0; x <= 4.0; x += 0.1) {
    for (double y = 0.1; y <= 0.9; y += 0.1)
      observation.points.push_back(Seen(id++, {x, y, 0.0}, pose));
  }
  for (double y = -0.9; y <= -0.1; y += 0.1) {
    for (double z = 0.1; z <= 0.4; z += 0.05)
      observation.points.push_back(Seen(id++, {3.0, y, z}, pose));
  }
  // The floor patch's pixels: v = 360 + 900 / x, u = 480 - 900 y / x; the box's u in
  // [510, 750], v in [540, 630].
  observation.detections = {Box("bed", {240, 470, 200, 300}), Box("bed", {500, 470, 260, 200})};
  MappingSettings settings;
  VolumeStats stats;
  std::vector<ObjectVolume> volumes = BuildVolumes(observation, settings, &stats);
  ASSERT_EQ(volumes.size(), 1u);
  EXPECT_LT(volumes[0].box.centre_m.y(), 0);  // the real one
  EXPECT_EQ(stats.on_floor, 1);
  EXPECT_EQ(stats.without_points, 0);
  settings.max_floor_share = 1.0;  // off: the pattern has no points above the floor either
  EXPECT_EQ(BuildVolumes(observation, settings, &stats).size(), 1u);
  EXPECT_EQ(stats.without_points, 1);
}

TEST(VolumeBuilder, ABoxHoldingTooFewPointsOfAnObjectIsNoVolume) {
  const Eigen::Isometry3d pose = LookingAlongX();  // at 1 m above the floor (z = 0)
  // A box the detector misplaced beside an object: two of its points at 2 m, and through the
  // box the floor beyond, past the rear the box's size allows (u in [380, 620], v in [500, 680]).
  MapObservation observation;
  observation.world_from_cam = pose;
  uint64_t id = 0;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(3.6, 0, 0), Eigen::Vector3d(3.8, 0.1, 0),
                                   Eigen::Vector3d(4.0, -0.1, 0), Eigen::Vector3d(3.7, 0.05, 0)})
    observation.points.push_back(Seen(id++, p, pose));
  observation.points.push_back(Seen(id++, {2.0, 0.0, 0.5}, pose));
  observation.points.push_back(Seen(id++, {2.0, 0.1, 0.6}, pose));
  observation.detections = {Box("chair", {380, 500, 240, 180})};
  MappingSettings settings;
  ASSERT_EQ(settings.min_points_in_box, 3);
  VolumeStats stats;
  EXPECT_TRUE(BuildVolumes(observation, settings, &stats).empty());
  EXPECT_EQ(stats.without_points, 1);
  EXPECT_EQ(stats.on_floor, 0);
  observation.points.push_back(Seen(id++, {2.0, -0.1, 0.55}, pose));  // a third
  const std::vector<ObjectVolume> volumes = BuildVolumes(observation, settings);
  ASSERT_EQ(volumes.size(), 1u);
  EXPECT_GT(volumes[0].box.centre_m.x(), 2.0);  // from the object's front, not the floor's
  EXPECT_LT(volumes[0].box.centre_m.x(), 2.5);
  EXPECT_NEAR(volumes[0].range_m, 2.0, 0.05);  // its front's depth: the class vote's range
}

TEST(PaperRefinement, MergesContainedVolumesOfOneClassAndFiltersByAppearances) {
  MappingSettings settings;
  settings.paper_min_appearances = 3;
  std::vector<ObjectVolume> raw;
  for (int i = 0; i < 4; ++i)
    raw.push_back(Volume("chair", {1 + 0.02 * i, 1, 0.45}, {0.5, 0.5, 0.9}));
  raw.push_back(Volume("couch", {1, 1, 0.45}, {0.5, 0.5, 0.9}));     // other class: kept apart
  raw.push_back(Volume("chair", {4, 1, 0.45}, {0.5, 0.5, 0.9}));     // alone: never merged
  raw.push_back(Volume("chair", {1, 1, 0.45}, {0.01, 0.01, 0.01}));  // too small: not valid
  raw.push_back(Volume("chair", {1, 1, 0.45}, {0.3, 0.3, 0.3}));     // valid but 17x smaller: ratio
  const Refinement r = RefinePaper(raw, settings);
  EXPECT_EQ(r.stages.raw, 8);
  EXPECT_EQ(r.stages.valid, 7);
  EXPECT_EQ(r.stages.merged, 1);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.objects[0].appearances, 4);
  EXPECT_EQ(r.objects[0].class_name, "chair");
}

TEST(ObjectMap, MergesRepeatedViewsKeepsNeighboursApartAndVotesTheClass) {
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 10; ++i) {
    const double j = 0.02 * (i % 3 - 1);
    map.Add(
        Volume(i == 4 ? "couch" : "chair", {1 + j, 1 - j, 0.45}, {0.5 + j, 0.5, 0.9}, {1, 2, 3}));
    map.Add(Volume("chair", {2 + j, 1, 0.45}, {0.5, 0.5, 0.9}, {7, 8, 9}));
  }
  map.Add(Volume("chair", {5, 5, 0.45}, {0.5, 0.5, 0.9}));  // seen once: not reported
  const Refinement r = map.Objects({});
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_EQ(r.stages.merged, 3);
  for (const ObjectVolume& o : r.objects) {
    EXPECT_EQ(o.class_name, "chair");
    EXPECT_EQ(o.appearances, 10);
    EXPECT_NEAR(o.box.size_m.x(), 0.5, 0.05);  // carved: a little smaller than the views' spread
    EXPECT_GT(o.confidence, settings.min_confidence);
  }
  EXPECT_NEAR(std::abs(r.objects[0].box.centre_m.x() - r.objects[1].box.centre_m.x()), 1.0, 0.03);
}

// The angle between two yaws of a box, which looks the same turned by 90 deg.
double YawGap(double a_rad, double b_rad) {
  return std::abs(std::remainder(a_rad - b_rad, M_PI / 2));
}

// Views of a table turned 0.3 rad: boxes with a few centimetres of jitter, and a few lifted to
// the wrong depth, a metre off along their line of sight.
std::vector<OrientedBox> TableViews() {
  const OrientedBox table{{2, 1, 0.375}, {1.6, 0.8, 0.75}, 0.3};
  std::vector<OrientedBox> views;
  for (int k = 0; k < 20; ++k) {
    OrientedBox view = table;
    view.centre_m.x() += 0.03 * std::sin(k);
    view.centre_m.y() += 0.03 * std::cos(3 * k);
    view.size_m.x() += 0.04 * std::sin(5 * k);
    views.push_back(view);
  }
  for (int k = 0; k < 4; ++k) {
    OrientedBox wrong = table;
    wrong.centre_m.head<2>() += Eigen::Vector2d(-std::sin(0.3), std::cos(0.3));
    views.push_back(wrong);
  }
  return views;
}

TEST(FootprintVotes, TheFootprintMostViewsAgreeOnWithItsOwnTurn) {
  FootprintVotes votes({2.3, 0.8}, 2.0, 0.05);
  EXPECT_FALSE(votes.Estimate(0.5));
  for (const OrientedBox& view : TableViews()) votes.Add(view);
  const auto footprint = votes.Estimate(0.5);
  ASSERT_TRUE(footprint);
  EXPECT_LT((footprint->centre_m - Eigen::Vector2d(2, 1)).norm(), 0.04);
  EXPECT_LT(YawGap(footprint->yaw_rad, 0.3), 3 * M_PI / 180);
  EXPECT_NEAR(footprint->size_m.maxCoeff(), 1.6, 0.08);
  EXPECT_NEAR(footprint->size_m.minCoeff(), 0.8, 0.08);
  // Asked for what every view covers: nothing, so the cells the most views cover.
  EXPECT_NEAR(votes.Estimate(1.0)->size_m.maxCoeff(), 1.6, 0.15);
  // Given the walls' turn: 23 deg from them the table stays turned; 3 deg, it is squared to them.
  EXPECT_LT(YawGap(votes.Estimate(0.5, -0.1)->yaw_rad, 0.3), 3 * M_PI / 180);
  const auto squared = votes.Estimate(0.5, 0.25);
  EXPECT_DOUBLE_EQ(squared->yaw_rad, 0.25);
  EXPECT_LT((squared->centre_m - Eigen::Vector2d(2, 1)).norm(), 0.05);
  EXPECT_NEAR(squared->size_m.maxCoeff(), 1.64, 0.08);
  EXPECT_NEAR(squared->size_m.minCoeff(), 0.88, 0.08);
}

TEST(ObjectMap, AnObjectKeepsTheFootprintMostViewsAgreeOn) {
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (const OrientedBox& view : TableViews()) {
    ObjectVolume volume = Volume("dining table", view.centre_m, view.size_m);
    volume.box.yaw_rad = view.yaw_rad;
    map.Add(volume);
  }
  const Refinement r = map.Objects({});
  ASSERT_EQ(r.objects.size(), 1u);
  const OrientedBox& box = r.objects[0].box;
  EXPECT_LT((box.centre_m - Eigen::Vector3d(2, 1, 0.375)).norm(), 0.04);
  EXPECT_LT(YawGap(box.yaw_rad, 0.3), 3 * M_PI / 180);
  EXPECT_NEAR(box.size_m.head<2>().maxCoeff(), 1.6, 0.08);
  EXPECT_NEAR(box.size_m.z(), 0.75, 0.01);
}

TEST(ObjectMap, AFewConfusedDetectionsJoinTheWellSeenObjectTheyAreIn) {
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 30; ++i) map.Add(Volume("dining table", {2, 1, 0.375}, {1.2, 0.8, 0.75}));
  // Smaller boxes inside it (IoU about 0.2: too weak to join across classes as they come).
  for (int i = 0; i < 6; ++i) map.Add(Volume("backpack", {2.2, 1, 0.3}, {0.6, 0.5, 0.6}));
  const Refinement r = map.Objects({});
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.objects[0].class_name, "dining table");
  EXPECT_EQ(r.objects[0].appearances, 36);
  EXPECT_EQ(r.stages.merged, 2);
}

TEST(ObjectMap, AnObjectOutsideTheMostVotedClassesSizeTakesTheNextOne) {
  MappingSettings settings;
  const auto voted = [&](const std::string& most, const std::string& next,
                         const Eigen::Vector3d& size) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i) map.Add(Volume(i % 3 == 2 ? next : most, {2, 1, size.z() / 2}, size));
    const Refinement r = map.Objects({});
    return r.objects.size() == 1 ? r.objects[0].class_name : "";
  };
  // Seen in parts, a bench's views are more often taken for chairs; 1.4 m long, it is no chair.
  EXPECT_EQ(voted("chair", "bench", {1.4, 0.45, 0.5}), "bench");
  EXPECT_EQ(voted("chair", "bench", {0.5, 0.5, 0.9}), "chair");
  // A couch taken for a bed: 0.7 m across, it is no bed.
  EXPECT_EQ(voted("bed", "couch", {2.0, 0.7, 0.85}), "couch");
  EXPECT_EQ(voted("bed", "couch", {2.0, 1.4, 0.6}), "bed");
  settings.size_limits = {};  // no size limits: the votes alone
  EXPECT_EQ(voted("chair", "bench", {1.4, 0.45, 0.5}), "chair");
  EXPECT_EQ(voted("bed", "couch", {2.0, 0.7, 0.85}), "bed");
}

TEST(ObjectMap, AFarViewsClassCountsLessThanANearOnes) {
  MappingSettings settings;
  const auto voted = [&](double far_range_m) {
    ObjectMap map(kCamera, settings);
    // Hovering 5 m off, the views name a small table a chair; flying nearer, a table.
    for (int i = 0; i < 30; ++i) {
      ObjectVolume view =
          Volume(i % 3 == 2 ? "dining table" : "chair", {2, 1, 0.375}, {0.8, 0.7, 0.75});
      view.range_m = i % 3 == 2 ? 2.0 : far_range_m;
      map.Add(view);
    }
    const Refinement r = map.Objects({});
    return r.objects.size() == 1 ? r.objects[0].class_name : "";
  };
  EXPECT_EQ(voted(5.0), "dining table");
  EXPECT_EQ(voted(2.5), "chair");  // as sure as the near views: the votes alone
}

TEST(ObjectMap, AFewStrayViewsBesideAWellSeenObjectOfTheirClassAreOfIt) {
  MappingSettings settings;
  const auto reported = [&](int stray_views) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i) map.Add(Volume("chair", {2, 1, 0.45}, {0.5, 0.5, 0.9}));
    // Beside it, not touching it, 0.4 m from its centre.
    for (int i = 0; i < stray_views; ++i) map.Add(Volume("chair", {2.4, 1, 0.45}, {0.2, 0.2, 0.9}));
    return map.Objects({}).objects.size();
  };
  EXPECT_EQ(reported(6), 1u);
  EXPECT_EQ(reported(30), 2u);  // as well seen: another chair
}

TEST(ObjectMap, AFewViewsOfAnotherClassTouchingAWellSeenObjectAreOfIt) {
  // A few views naming a chair and the gap beside it a table: a box that touches the chair's,
  // its centre outside it (IoU 0.17, too weak to join as they come).
  MappingSettings settings;
  const auto classes = [&](int table_views, double table_x_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i) map.Add(Volume("chair", {2, 1, 0.45}, {0.5, 0.5, 0.9}));
    for (int i = 0; i < table_views; ++i)
      map.Add(Volume("dining table", {table_x_m, 1, 0.45}, {0.4, 0.4, 0.9}));
    return ReportedClasses(map);
  };
  EXPECT_EQ(classes(7, 2.3), "chair;");                // a quarter of its views
  EXPECT_EQ(classes(10, 2.3), "chair;dining table;");  // a third: a table beside it
  EXPECT_EQ(classes(7, 2.47), "chair;dining table;");  // not touching it: another thing
}

TEST(ObjectMap, APieceOfAChairNamedATableNarrowerThanATableIsNoTable) {
  // A chair's box split along the corridor: the chair piece well seen, and touching it a piece
  // 0.26 m wide named a table in a third as many views (a live Tello minute's corridor). Their
  // union would be a chair or a small table, so they stay two; the table piece, narrower than
  // any table, is no object. As wide as a table, it is one.
  MappingSettings settings;
  const auto classes = [&](double table_width_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 150; ++i) map.Add(Volume("chair", {3.78, 0.4, 0.48}, {0.3, 0.48, 0.96}));
    for (int i = 0; i < 48; ++i)
      map.Add(Volume("dining table", {3.78 - 0.15 - table_width_m / 2, 0.42, 0.5},
                     {table_width_m, 0.44, 1.0}));
    return ReportedClasses(map);
  };
  EXPECT_EQ(classes(0.26), "chair;");
  EXPECT_EQ(classes(0.42), "chair;dining table;");
}

TEST(ObjectMap, AFewViewsOfAnotherClassAtAWellSeenTablesCornerAreOfIt) {
  // A table's south-west corner named a chair in a few views: the box overlaps the table's by
  // 3 cm, its centre 0.58 m from the table's (near the table, not its centre).
  MappingSettings settings;
  const auto classes = [&](double chair_y_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 40; ++i) map.Add(Volume("dining table", {6.0, 1.8, 0.45}, {1.3, 0.7, 0.9}));
    for (int i = 0; i < 8; ++i) map.Add(Volume("chair", {5.6, chair_y_m, 0.45}, {0.5, 0.2, 0.9}));
    return ReportedClasses(map);
  };
  EXPECT_EQ(classes(1.38), "dining table;");
  EXPECT_EQ(classes(1.3), "dining table;chair;");  // 5 cm from it: another thing
}

TEST(ObjectMap, TwoBoxesOfAClassThatOverlapAreOneObjectThoughEachIsWellSeen) {
  // A plant whose views fall into two clusters, 0.25 m apart and overlapping; as far apart but
  // with room between them, two plants.
  MappingSettings settings;
  const auto reported = [&](double size_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i) {
      map.Add(Volume("potted plant", {5.05, 0.3, 0.5}, {size_m, size_m, 1.0}));
      map.Add(Volume("potted plant", {5.1, 0.55, 0.5}, {size_m, size_m, 1.0}));
    }
    return map.Objects({}).objects.size();
  };
  EXPECT_EQ(reported(0.3), 1u);
  EXPECT_EQ(reported(0.15), 2u);
}

TEST(ObjectMap, AChairAtATableStaysAChairThoughTheTableOnceWasTakenForOne) {
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  const std::vector<uint64_t> end_points = {1, 2, 3, 4};  // the table's east end, by the chair
  map.Add(Volume("dining table", {2, 1, 0.375}, {1.6, 0.8, 0.75}, end_points));
  map.Add(Volume("chair", {2, 1, 0.375}, {1.6, 0.8, 0.75}, end_points));  // the table, misnamed
  for (int i = 0; i < 20; ++i)
    map.Add(Volume("dining table", {2, 1, 0.375}, {1.6, 0.8, 0.75}, end_points));
  // The chair's boxes take in the table's end: they share its points, not its volume.
  for (int i = 0; i < 10; ++i)
    map.Add(Volume("chair", {2.95, 1, 0.45}, {0.5, 0.5, 0.9}, end_points));
  const Refinement r = map.Objects({});
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_EQ(r.objects[0].class_name, "dining table");
  EXPECT_EQ(r.objects[1].class_name, "chair");
  EXPECT_EQ(r.objects[1].appearances, 10);
}

TEST(ObjectMap, ABoxMostlyInsideAnotherIsOneObjectWhateverTheClasses) {
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  // A plant seen as a thin slab from one side, and as a bench, a little bigger, from another.
  for (int i = 0; i < 11; ++i) map.Add(Volume("potted plant", {8.56, 0.92, 0.5}, {0.1, 0.4, 1.0}));
  for (int i = 0; i < 10; ++i) map.Add(Volume("bench", {8.73, 0.89, 0.55}, {0.4, 0.55, 1.1}));
  const Refinement r = map.Objects({});
  EXPECT_EQ(r.stages.merged, 2);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.objects[0].appearances, 21);
}

TEST(ObjectMap, ABoxInsideAnotherTakesTheClassTheirVotesTogetherChoose) {
  // A table's near half seen by many views, named a chair; the whole table, around it, by fewer
  // that name it a table more surely. The better-seen box takes in the other, and their votes
  // together make it a table; with the whole's views unsure, it stays a chair. A few views
  // (a quarter or fewer) are confused ones, however sure, and rename nothing: the chair's 24
  // views from 6 m (their votes a quarter each) keep it a chair, though the table's 6 outvote them.
  MappingSettings settings;
  const auto names = [&](int half_views, double half_range_m, double whole_confidence) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < half_views; ++i) {
      ObjectVolume half = Volume("chair", {5.6, 1.8, 0.4}, {0.45, 0.45, 0.8});
      half.confidence = 0.4;
      half.range_m = half_range_m;
      map.Add(half);
    }
    for (int i = 0; i < 6; ++i) {
      ObjectVolume whole = Volume("dining table", {6.0, 1.8, 0.45}, {1.4, 0.9, 0.9});
      whole.confidence = whole_confidence;
      map.Add(whole);
    }
    const Refinement r = map.Objects({});
    return std::to_string(r.stages.merged) + " " + ReportedClasses(map);
  };
  EXPECT_EQ(names(12, 2.0, 0.9), "2 dining table;");
  EXPECT_EQ(names(12, 2.0, 0.5), "2 chair;");
  EXPECT_EQ(names(24, 6.0, 0.9), "2 chair;");
}

TEST(ObjectMap, AFaceSeenFromOneSideInsideAnotherBoxIsAFaceOfItsThing) {
  // A table's front, seen only from the front by many views that name it a chair (pictures of
  // chairs on it), and the table around it by fewer: the front's depth unseen (10 cm, or 20 cm of
  // the table's 65), the table's box is the thing's, and too long for a chair, it is the table.
  // A box as deep as a chair's seen there is the chair the votes choose, in its own box.
  MappingSettings settings;
  const auto found = [&](double front_depth_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i)
      map.Add(Volume("chair", {2.3, 0.86, 0.375}, {0.8, front_depth_m, 0.75}));
    for (int i = 0; i < 12; ++i)
      map.Add(Volume("dining table", {2.0, 0.6, 0.375}, {1.4, 0.65, 0.75}));
    std::string objects;
    for (const ObjectVolume& o : map.Objects({}).objects)
      objects += fmt::format("{} {:.2f};", o.class_name, o.box.size_m.head<2>().maxCoeff());
    return objects;
  };
  EXPECT_EQ(found(0.1), "dining table 1.40;");
  EXPECT_EQ(found(0.2), "dining table 1.40;");
  EXPECT_EQ(found(0.45), "chair 0.80;");
}

TEST(ObjectMap, AChairTouchingATableWhoseFrontWasNamedAChairIsAChair) {
  // The table of the test above, its front named a chair by more views than saw the table, and
  // a chair seen in 8 views touching its west end. The table took in its front's views, four
  // times the chair's, but its votes for a table are not four times the chair's for a chair:
  // the chair is not a few confused views of the table. With the table's views four times the
  // chair's, it is.
  MappingSettings settings;
  const auto found = [&](int table_views) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i) map.Add(Volume("chair", {2.3, 0.86, 0.375}, {0.8, 0.1, 0.75}));
    for (int i = 0; i < table_views; ++i)
      map.Add(Volume("dining table", {2.0, 0.6, 0.375}, {1.4, 0.65, 0.75}));
    for (int i = 0; i < 8; ++i) map.Add(Volume("chair", {1.06, 0.62, 0.45}, {0.5, 0.5, 0.9}));
    return ReportedClasses(map);
  };
  EXPECT_EQ(found(12), "dining table;chair;");
  EXPECT_EQ(found(32), "dining table;");
}

TEST(ObjectMap, APlantAndTheChairBesideItAreTwoThoughTheirTopsAreLevel) {
  // Their tops 7 cm apart and together too long for a chair: not the parts of one long thing,
  // as a bench's end and the rest of it are.
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 24; ++i) {
    map.Add(Volume("potted plant", {5.14, 0.5, 0.52}, {0.36, 0.32, 1.04}));
    map.Add(Volume("potted plant", {5.14, 0.5, 0.52}, {0.36, 0.32, 1.04}));
    map.Add(Volume("chair", {5.9, 0.47, 0.485}, {0.43, 0.31, 0.97}));
  }
  EXPECT_EQ(ReportedClasses(map), "potted plant;chair;");
}

TEST(ObjectMap, AThinBoxSeenFromOneSideIsDeepenedToTheClassItsVotesChoose) {
  // A table's west end, 0.3 m deep, seen only from the west (so its depth is its front face's),
  // two views in three named a table: too thin for a table, the box is one, deepened to a
  // table's least width away from the cameras. With a wall's points where that depth would go,
  // the views did see its rear, and it is the chair its size allows.
  MappingSettings settings;
  const auto objects = [&](bool wall_behind) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i) {
      map.Add(SeenFrom(Volume(i % 3 ? "dining table" : "chair", {5.55, 1.8, 0.4}, {0.72, 0.3, 0.8}),
                       0));
    }
    std::vector<Eigen::Vector3d> points;
    for (double y = 1.5; wall_behind && y < 2.1; y += 0.05)
      for (double z = 0.1; z < 0.8; z += 0.1) points.emplace_back(5.75, y, z);
    return CentresAndDepths(map, points, 0);
  };
  EXPECT_EQ(objects(false), "dining table 5.60 0.40;");
  EXPECT_EQ(objects(true), "chair 5.55 0.30;");
}

TEST(ObjectMap, ACouchSeenFromItsFrontAloneIsAsDeepAsACouch) {
  // A couch's front, 0.3 m deep, seen from the room to its south by views 40 deg either side:
  // the couch is deepened to a couch's depth away from the cameras, though the map has points of
  // its top there (seen over its front). With points lower down there, hidden behind its front
  // but seen, the views did see its rear and it stays as deep as they show.
  MappingSettings settings;
  const auto objects = [&](double points_z_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i)
      map.Add(SeenFrom(Volume("couch", {3.5, 4.15, 0.45}, {1.5, 0.3, 0.9}), 50 + 40 * (i % 3)));
    std::vector<Eigen::Vector3d> points;
    for (double x = 3.0; x < 4.0; x += 0.1)
      for (double y = 4.4; y < 4.9; y += 0.1) points.emplace_back(x, y, points_z_m);
    return CentresAndDepths(map, points, 1);
  };
  EXPECT_EQ(objects(0.85), "couch 4.40 0.80;");
  EXPECT_EQ(objects(0.5), "couch 4.15 0.30;");
}

TEST(ObjectMap, ATablesEndsSeenEachFromItsOwnSideAreOneTableTwoChairsStayTwo) {
  // A 1.2 m table along x at (6, 1.8): flying out, the views see its west end as a thin box,
  // flying back its east end. Two chairs 0.2 m apart together are longer than a chair may be;
  // two more, seen as thin boxes, together are not, but a chair is seen whole from anywhere.
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 10; ++i) {
    const double j = 0.01 * (i % 3 - 1);
    map.Add(Volume("dining table", {5.5 + j, 1.8, 0.375}, {0.2, 0.7, 0.75}));
    map.Add(Volume("dining table", {6.5 + j, 1.8, 0.375}, {0.2, 0.7, 0.75}));
    map.Add(Volume("chair", {3.0 + j, 0.35, 0.45}, {0.5, 0.5, 0.9}));
    map.Add(Volume("chair", {3.7 + j, 0.35, 0.45}, {0.5, 0.5, 0.9}));
    map.Add(Volume("chair", {8.0 + j, 0.35, 0.45}, {0.2, 0.45, 0.9}));
    map.Add(Volume("chair", {8.7 + j, 0.35, 0.45}, {0.2, 0.45, 0.9}));
  }
  const Refinement r = map.Objects({});
  ASSERT_EQ(r.objects.size(), 5u);
  int chairs = 0;
  for (const ObjectVolume& o : r.objects) {
    if (o.class_name == "chair") {
      ++chairs;
      continue;
    }
    ASSERT_EQ(o.class_name, "dining table");
    EXPECT_NEAR(o.box.centre_m.x(), 6.0, 0.05);
    EXPECT_NEAR(o.box.size_m.head<2>().maxCoeff(), 1.2, 0.05);
  }
  EXPECT_EQ(chairs, 4);
}

TEST(ObjectMap, TwoBoxesOfATableAreItsEndsOnlyWithTheirTopsLevel) {
  // Two boxes named a table, 0.5 m apart in line: its two ends where their tops are level; with
  // one's 25 cm higher (a few views of the wall behind it), two things.
  MappingSettings settings;
  const auto tables = [&](double raised_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 10; ++i) {
      map.Add(Volume("dining table", {5.5, 1.8, 0.375}, {0.45, 0.7, 0.75}));
      map.Add(
          Volume("dining table", {6.45, 1.8, 0.375 + raised_m / 2}, {0.45, 0.7, 0.75 + raised_m}));
    }
    return ReportedClasses(map);
  };
  EXPECT_EQ(tables(0), "dining table;");
  EXPECT_EQ(tables(0.25), "dining table;dining table;");
}

TEST(ObjectMap, AChairsTwoSidesSeenFlyingOutAndBackAreOneChairTwoChairsSeenFromOneSideAreTwo) {
  // Flying east, the views see a chair's west side as a thin box; flying back, its east side,
  // deeper. Two chairs 0.2 m apart, both seen from the west as thin boxes, together would fit a
  // chair too. A raw volume's yaw is its camera's heading less 90 deg.
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 12; ++i) {
    const double j = 0.01 * (i % 3 - 1);
    map.Add(SeenFrom(Volume("chair", {2.78 + j, 0.35, 0.45}, {0.5, 0.1, 0.9}), 0));
    map.Add(SeenFrom(Volume("chair", {5.0 + j, 0.35, 0.45}, {0.5, 0.1, 0.9}), 0));
    map.Add(SeenFrom(Volume("chair", {5.7 + j, 0.35, 0.45}, {0.5, 0.1, 0.9}), 0));
    if (i < 6) map.Add(SeenFrom(Volume("chair", {3.2 + j, 0.4, 0.45}, {0.45, 0.4, 0.9}), 180));
  }
  const Refinement r = map.Objects({});
  ASSERT_EQ(r.objects.size(), 3u);
  for (const ObjectVolume& o : r.objects) {
    EXPECT_EQ(o.class_name, "chair");
    if (o.box.centre_m.x() > 4) continue;
    EXPECT_NEAR(o.box.centre_m.x(), 3.07, 0.05);
    EXPECT_NEAR(o.box.size_m.head<2>().maxCoeff(), 0.67, 0.05);
  }
}

TEST(ObjectMap, ABenchsEndTakenForAChairIsTheBenchAChairByATableIsNot) {
  // A 1.5 m bench along a wall, its tops at 0.8 m: its west end seen end-on was named a chair, a
  // stretch of its middle a bench, 0.6 m apart. A chair (top 0.9 m) 0.25 m from the end of a
  // table seen only there (top 0.75 m); a few views naming a chair and its neighbour's gap a
  // table, their tops level, beside a well-seen chair.
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 10; ++i) {
    const double j = 0.01 * (i % 3 - 1);
    map.Add(Volume("chair", {3.85 + j, 0.3, 0.4}, {0.2, 0.55, 0.8}));
    map.Add(Volume("bench", {4.75 + j, 0.25, 0.4}, {0.5, 0.6, 0.8}));
    map.Add(Volume("chair", {8.7 + j, 3, 0.45}, {0.45, 0.5, 0.9}));
    map.Add(Volume("dining table", {9.4 + j, 3, 0.375}, {0.45, 0.8, 0.75}));
    for (int k = 0; k < 8; ++k) map.Add(Volume("chair", {3 + j, 6, 0.45}, {0.45, 0.5, 0.9}));
    if (i < 4) {
      for (int k = 0; k < 3; ++k)
        map.Add(Volume("dining table", {3.7 + j, 6, 0.45}, {0.45, 0.5, 0.9}));
    }
  }
  const Refinement r = map.Objects({});
  std::map<std::string, int> classes;
  for (const ObjectVolume& o : r.objects) {
    ++classes[o.class_name];
    if (o.class_name != "bench") continue;
    EXPECT_NEAR(o.box.centre_m.x(), 4.375, 0.05);
    EXPECT_NEAR(o.box.size_m.head<2>().maxCoeff(), 1.25, 0.05);
  }
  EXPECT_EQ(classes["bench"], 1);
  EXPECT_EQ(classes["chair"], 2);
  EXPECT_EQ(classes["dining table"], 2);
}

TEST(ObjectMap, ABenchsEndSeenEndOnFromAfarIsTheBenchThoughItsTopIsLower) {
  // The bench's west end seen end-on from afar, a thin face named a chair, its top 8 cm below
  // that of the bench's middle; a deeper box so far below is not the bench's end.
  MappingSettings settings;
  const auto classes = [&](double end_depth_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 10; ++i) {
      const double j = 0.01 * (i % 3 - 1);
      map.Add(Volume("chair", {3.76 + j, 0.28, 0.36}, {end_depth_m, 0.48, 0.72}));
      map.Add(Volume("bench", {4.95 + j, 0.22, 0.4}, {0.6, 0.47, 0.8}));
    }
    return ReportedClasses(map);
  };
  EXPECT_EQ(classes(0.1), "bench;");
  EXPECT_EQ(classes(0.3), "chair;bench;");
}

TEST(ObjectMap, ABenchsEndSeenOnlyFlyingTowardItIsTheBenchWhateverItsLength) {
  // Flying east along a passage, a bench's west end ahead is named a chair (0.3 m of it); flying
  // back, the rest of it (1.25 m) a bench. Together 1.6 m: too long for a chair. A chair that
  // the views also saw from the east, as a chair, stays a chair beside the bench.
  MappingSettings settings;
  const auto classes = [&](bool chair_seen_from_both_sides) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 40; ++i) {
      const double j = 0.01 * (i % 3 - 1);
      const double chair_heading_deg = chair_seen_from_both_sides && i % 2 ? 180 : 0;
      map.Add(
          SeenFrom(Volume("chair", {3.83 + j, 0.28, 0.37}, {0.55, 0.3, 0.74}), chair_heading_deg));
      if (i < 30) map.Add(SeenFrom(Volume("bench", {4.67 + j, 0.28, 0.4}, {0.7, 1.25, 0.79}), 180));
    }
    std::string names;
    for (const ObjectVolume& o : map.Objects({}).objects) {
      names += o.class_name;
      if (o.class_name == "bench") names += fmt::format(" {:.1f} m", o.box.size_m.maxCoeff());
      names += ";";
    }
    return names;
  };
  EXPECT_EQ(classes(false), "bench 1.6 m;");
  EXPECT_EQ(classes(true), "chair;bench 1.2 m;");
}

TEST(ObjectMap, TwoChairsSideBySideOneTakenForATableStayTwoSeenEachFromBeyondIt) {
  // Flying east, the west chair (its box 0.7 m along the wall); flying back, the east one, named
  // a table (0.65 m). Together 1.3 m would keep to a table, but neither is a short end of it.
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 40; ++i) {
    const double j = 0.01 * (i % 3 - 1);
    map.Add(SeenFrom(Volume("chair", {3.03 + j, 0.39, 0.5}, {0.6, 0.7, 1.0}), 0));
    map.Add(SeenFrom(Volume("dining table", {3.65 + j, 0.4, 0.5}, {0.47, 0.65, 1.0}), 180));
  }
  EXPECT_EQ(ReportedClasses(map), "chair;dining table;");
}

TEST(ObjectMap, ATablesFacesSeenEachFromBeyondItAreTheTableThoughOneIsDeep) {
  // Flying east, a table's west face (half the views a chair, half a table); flying back, its
  // east side, 0.75 m deep (more than half the whole), a few views naming it a suitcase. Neither
  // class keeps to the 1.2 m whole; the table their views voted for does. Seen from one side,
  // the two stay apart.
  MappingSettings settings;
  const auto names = [&](double east_heading_deg) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 40; ++i) {
      const double j = 0.01 * (i % 3 - 1);
      map.Add(SeenFrom(
          Volume(i % 2 ? "dining table" : "chair", {5.45 + j, 1.78, 0.4}, {0.75, 0.3, 0.8}), 0));
    }
    for (int i = 0; i < 12; ++i) {
      ObjectVolume east = Volume("suitcase", {6.15, 1.78, 0.4}, {0.75, 0.75, 0.8});
      east.confidence = 0.3;
      map.Add(SeenFrom(east, east_heading_deg));
    }
    return ReportedClasses(map);
  };
  EXPECT_EQ(names(180), "dining table;");
  EXPECT_EQ(names(0), "chair;");
}

TEST(ObjectMap, ATablesTwoSidesEachSeenFromBeyondItAreOneTableThoughOneIsOverHalfOfIt) {
  // Flying east, a 1.1 m table's west end, 0.4 m deep; flying back, its east side, 0.68 m deep,
  // more than half the whole; both named a table. Seen from beyond each, they are one table;
  // seen both from the west, two.
  MappingSettings settings;
  const auto objects = [&](double east_heading_deg) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 30; ++i) {
      const double j = 0.01 * (i % 3 - 1);
      map.Add(SeenFrom(Volume("dining table", {5.65 + j, 1.8, 0.4}, {0.72, 0.4, 0.8}), 0));
      if (i % 3 == 0)
        map.Add(SeenFrom(Volume("dining table", {6.21, 1.8, 0.45}, {0.7, 0.68, 0.9}),
                         east_heading_deg));
    }
    std::string found;
    for (const ObjectVolume& o : map.Objects({}).objects)
      found += fmt::format("{:.1f};", o.box.size_m.head<2>().maxCoeff());
    return found;
  };
  EXPECT_EQ(objects(180), "1.1;");
  EXPECT_EQ(objects(0), "0.7;0.7;");
}

TEST(ObjectMap, TwoPiecesOfAThingEachSeenTooLittleTogetherAreIt) {
  // A bench along a wall: 6 views made a box of it seen side on, 8 one of its end seen end-on,
  // each too few (with this confidence) to be reported, nor are they one box as they came
  // (their overlap is small). Together they are one bench; one piece alone, or two pieces of
  // other classes, are nothing.
  MappingSettings settings;
  const auto names = [&](int side_views, const std::string& end_class) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 8; ++i) {
      const double j = 0.01 * (i % 3 - 1);
      ObjectVolume side = Volume("bench", {0.54 + j, 2.5, 0.32}, {0.2, 1.6, 0.64});
      ObjectVolume end = Volume(end_class, {0.43 + j, 2.09, 0.38}, {1.0, 0.45, 0.77});
      side.confidence = end.confidence = 0.37;  // 0.37 (1 - exp(-8 / 5)) = 0.29
      if (i < side_views) map.Add(side);
      map.Add(end);
    }
    return ReportedClasses(map);
  };
  EXPECT_EQ(names(6, "bench"), "bench;");
  EXPECT_EQ(names(0, "bench"), "");
  EXPECT_EQ(names(6, "chair"), "");
}

TEST(ObjectMap, ATablesEndsNamedAChairAndASuitcaseAreTheTable) {
  // A table 1.3 m long seen end-on from the west (a face half the views name a chair, half a
  // table) and, for a few views with little confidence, from the east (named a suitcase, too
  // few to be reported on its own). Together they are the table their views also voted for;
  // without those votes, or with the ends' tops over 8 cm apart, they stay what they were.
  MappingSettings settings;
  const auto objects = [&](int table_every, double east_top_m) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 40; ++i) {
      const double j = 0.01 * (i % 3 - 1);
      map.Add(Volume(table_every && i % table_every == 0 ? "dining table" : "chair",
                     {5.45 + j, 1.78, 0.47}, {0.3, 0.75, 0.8}));
    }
    for (int i = 0; i < 12; ++i) {
      ObjectVolume east = Volume("suitcase", {6.47, 1.78, east_top_m - 0.4}, {0.3, 0.75, 0.8});
      east.confidence = 0.3;  // 0.3 (1 - exp(-12 / 5)) = 0.27: under min_confidence
      map.Add(east);
    }
    std::string found;
    for (const ObjectVolume& o : map.Objects({}).objects) {
      found += o.class_name + (o.box.size_m.x() > 1.2 ? " whole;" : ";");
    }
    return found;
  };
  EXPECT_EQ(objects(2, 0.87), "dining table whole;");
  EXPECT_EQ(objects(2, 0.94), "dining table whole;");  // the near face's top seen 7 cm higher
  EXPECT_EQ(objects(4, 0.87), "chair;");  // a table in a quarter of the views: a chair's
  EXPECT_EQ(objects(0, 0.87), "chair;");
  EXPECT_EQ(objects(2, 1.0), "chair;");
}

TEST(ObjectMap, ABoxEndsAtTheFacesItsPointsShowTheCameras) {
  // A table at y 0.2 to 1.0 against a wall, seen from the room to its north: the views' boxes
  // reach 0.25 m past its north face (where two views at an angle meet); its points are on
  // that face and its top. Its south side, which no view saw, keeps the views' extent.
  MappingSettings settings;
  std::unordered_map<uint64_t, Eigen::Vector3d> positions;
  std::vector<uint64_t> ids;
  for (double x = 1.25; x < 2.8; x += 0.1) {
    for (double z = 0.1; z < 0.75; z += 0.1) {
      positions[ids.size()] = Eigen::Vector3d(x, 1.0, z);
      ids.push_back(ids.size());
    }
    positions[ids.size()] = Eigen::Vector3d(x, 0.8, 0.75);
    ids.push_back(ids.size());
  }
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 20; ++i) {
    ObjectVolume view = Volume("dining table", {2, 0.65, 0.375}, {1.6, 1.2, 0.75}, ids);
    view.box.yaw_rad = M_PI + (i % 2 ? 1 : -1) * 0.5;  // cameras to the north-east and north-west
    view.box.size_m.x() = 1.6 * std::cos(0.5) + 1.2 * std::sin(0.5);
    map.Add(view);
  }
  const Refinement seen = map.Objects({}, {.room_yaw_rad = 0.0});
  const Refinement fitted = map.Objects({}, {.positions = &positions, .room_yaw_rad = 0.0});
  ASSERT_EQ(seen.objects.size(), 1u);
  ASSERT_EQ(fitted.objects.size(), 1u);
  const OrientedBox& before = seen.objects[0].box;
  const OrientedBox& after = fitted.objects[0].box;
  EXPECT_GT(before.centre_m.y() + before.size_m.y() / 2, 1.15);
  EXPECT_NEAR(after.centre_m.y() + after.size_m.y() / 2, 1.03, 0.02);
  EXPECT_NEAR(after.centre_m.y() - after.size_m.y() / 2,
              before.centre_m.y() - before.size_m.y() / 2, 1e-9);
}

TEST(ObjectMap, AnObjectOutsideItsClassesSizeIsNotReported) {
  MappingSettings settings;
  const auto reported = [&](const Eigen::Vector3d& size) {
    ObjectMap map(kCamera, settings);
    for (int i = 0; i < 10; ++i) map.Add(Volume("vase", {0.05, 1.2, 1.4}, size));
    return map.Objects({}).objects.size();
  };
  EXPECT_EQ(reported({0.1, 1.5, 1.27}), 0u);  // a picture on the wall taken for a vase
  EXPECT_EQ(reported({0.3, 0.3, 0.5}), 1u);
}

TEST(ObjectMap, AChairFloatingAboveTheFloorIsNotReportedATelevisionMayHang) {
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 10; ++i) {
    map.Add(Volume("chair", {1, 1, 0.45}, {0.5, 0.5, 0.9}));
    map.Add(Volume("chair", {3, 1, 0.2 + 0.45}, {0.5, 0.5, 0.9}));  // 20 cm up: a noisy floor
    map.Add(Volume("chair", {5, 1, 1.2}, {0.5, 0.5, 0.6}));         // underside 0.9 m up
    map.Add(Volume("tv", {7, 1, 1.3}, {1.0, 0.1, 0.6}));
  }
  const Refinement r = map.Objects({});
  ASSERT_EQ(r.objects.size(), 3u);
  for (const ObjectVolume& o : r.objects) EXPECT_NE(o.box.centre_m.x(), 5);
  settings.max_floor_gap_m = 0.1;
  ObjectMap strict(kCamera, settings);
  for (int i = 0; i < 10; ++i) strict.Add(Volume("chair", {3, 1, 0.2 + 0.45}, {0.5, 0.5, 0.9}));
  EXPECT_TRUE(strict.Objects({}).objects.empty());
}

TEST(ObjectMap, AnObjectAlreadyReportedStaysDownToTheKeepConfidence) {
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 8; ++i) {
    ObjectVolume v = Volume("potted plant", {3, 0, 0.5}, {0.4, 0.4, 1.0});
    v.confidence = 0.27;  // 0.27 (1 - exp(-8 / 5)) = 0.22: under min_confidence, over keep
    map.Add(v);
  }
  EXPECT_TRUE(map.Objects({}).objects.empty());
  const Refinement kept = map.Objects({{"potted plant", {3.3, 0, 0.5}}});
  ASSERT_EQ(kept.objects.size(), 1u);
  EXPECT_GT(kept.objects[0].confidence, settings.keep_confidence);
  EXPECT_LT(kept.objects[0].confidence, settings.min_confidence);
  EXPECT_TRUE(map.Objects({{"vase", {3, 0, 0.5}}}).objects.empty());            // another class
  EXPECT_TRUE(map.Objects({{"potted plant", {3.6, 0, 0.5}}}).objects.empty());  // elsewhere
  settings.keep_confidence = 0.25;
  ObjectMap strict(kCamera, settings);
  for (int i = 0; i < 8; ++i) {
    ObjectVolume v = Volume("potted plant", {3, 0, 0.5}, {0.4, 0.4, 1.0});
    v.confidence = 0.27;
    strict.Add(v);
  }
  EXPECT_TRUE(strict.Objects({{"potted plant", {3, 0, 0.5}}}).objects.empty());
}

TEST(ObjectMap, DropsAnObjectThatGoodViewsSeeThrough) {
  MappingSettings settings;
  ObjectMap map(kCamera, settings);
  for (int i = 0; i < 6; ++i) map.Add(Volume("backpack", {3, 0, 1}, {0.5, 0.5, 0.6}));
  ASSERT_EQ(map.Objects({}).objects.size(), 1u);
  const Eigen::Isometry3d pose = LookingAlongX();
  for (int frame = 100; frame < 110; ++frame) {
    MapObservation observation;
    observation.frame_index = frame;
    observation.world_from_cam = pose;
    uint64_t id = 0;
    for (double y = -0.2; y <= 0.2; y += 0.05) {
      for (double z = 0.8; z <= 1.2; z += 0.05)
        observation.points.push_back(Seen(id++, {6.0, y, z}, pose));
    }
    map.Observe(observation);
  }
  EXPECT_TRUE(map.Objects({}).objects.empty());
}

TEST(FloorPlane, FindsTheFloorBelowATableTop) {
  std::vector<Eigen::Vector3d> points;
  for (double x = 0; x < 3; x += 0.1) {
    for (double y = 0; y < 3; y += 0.1) points.emplace_back(x, y, 0.02 + 0.01 * x);
  }
  for (double x = 0; x < 1; x += 0.05) {
    for (double y = 0; y < 1; y += 0.05) points.emplace_back(x, y, 0.4);
  }
  const FloorPlane floor = FitFloor(points);
  ASSERT_TRUE(floor.found);
  EXPECT_NEAR(floor.HeightAt({1, 1}), 0.03, 0.005);
  EXPECT_NEAR(floor.TiltDeg(), 0.57, 0.05);
  EXPECT_FALSE(FitFloor({{0, 0, 0}, {1, 0, 0}}).found);
}

// A SLAM map can hold a few wild points (a bad triangulation, a map of the wrong scale): they
// must not make the grid kilometres wide.
TEST(OccupancyGrid, WildPointsDoNotStretchTheGrid) {
  GridInput input;
  for (int i = 0; i < 2000; ++i)
    input.points_world.emplace_back(0.004 * i, (i % 2) * 4.0, 0.5);  // two 8 m walls, 4 m apart
  input.points_world.emplace_back(3e3, -5e4, 1.0);
  input.points_world.emplace_back(-1e9, 1e12, 1.0);
  input.views.push_back({Eigen::Vector3d(4, 2, 1.2), {}});
  const OccupancyGrid grid = BuildOccupancyGrid(input, MappingSettings{});
  EXPECT_LT(grid.width() * grid.cell_m, 10.0);
  EXPECT_LT(grid.height() * grid.cell_m, 6.0);
  EXPECT_GT(grid.width() * grid.cell_m, 8.0);  // the walls are kept whole
  EXPECT_TRUE(grid.Covers({7.99, 4.0}));
  EXPECT_FALSE(grid.Covers({3e3, -5e4}));
}

TEST(Judge, PassPinchAndFailByWidthAndLength) {
  const MobilityProfile ada{"ada", 0.915, 0.815, 0.61};
  EXPECT_EQ(Judge({1.0, 0.95, 1.2}, 0.02, ada).verdict, Verdict::kPass);
  std::vector<double> pinch(100, 1.0);
  for (int i = 40; i < 60; ++i) pinch[static_cast<size_t>(i)] = 0.85;  // 0.4 m at 850 mm
  EXPECT_EQ(Judge(pinch, 0.02, ada).verdict, Verdict::kPinch);
  EXPECT_NEAR(Judge(pinch, 0.02, ada).narrow_length_m, 0.4, 1e-9);
  for (int i = 20; i < 80; ++i) pinch[static_cast<size_t>(i)] = 0.85;  // 1.2 m: too long
  EXPECT_EQ(Judge(pinch, 0.02, ada).verdict, Verdict::kFail);
  EXPECT_EQ(Judge({1.0, 0.7, 1.0}, 0.02, ada).verdict, Verdict::kFail);
}

// A corridor 1.2 m wide (walls of points at y = 0 and 1.2) with a bench narrowing it.
struct Corridor {
  std::vector<Eigen::Vector3d> points;
  std::vector<MapObservation> views;
  Corridor() {
    for (double x = 0; x <= 6; x += 0.03) {
      for (double z = 0.1; z < 2.0; z += 0.1) {
        points.emplace_back(x, 0.0, z);
        points.emplace_back(x, 1.2, z);
      }
      for (double y = 0.05; y < 1.2; y += 0.1) points.emplace_back(x, y, 0.0);
    }
    for (double x = 0.5; x < 6; x += 0.5) {
      MapObservation view;
      view.world_from_cam.translation() = Eigen::Vector3d(x, 0.6, 1.2);
      for (size_t i = 0; i < points.size(); i += 7) view.points.push_back({i, points[i], {0, 0}});
      views.push_back(view);
    }
  }
  GridInput Input() const {
    GridInput input;
    input.points_world = points;
    for (const MapObservation& view : views)
      input.views.push_back(FloorViewOf(view, view.points.size()));
    input.floor = FitFloor(points);
    return input;
  }
};

TEST(OccupancyGrid, ARayStopsAtAFaceNotAtAStrayBeforeItButAtAThinThing) {
  GridInput input = Corridor().Input();
  // Two stray points 8 cm before the wall at y = 1.2 on the ray at x = 3; a thin pole of two
  // points 0.3 m before it at x = 4.5.
  for (const double z : {0.5, 1.0}) {
    input.points_world.emplace_back(3.0, 1.12, z);
    input.points_world.emplace_back(4.5, 0.9, z);
  }
  MappingSettings settings;
  settings.min_points_per_cell = 1;  // every point counts
  const OccupancyGrid grid = BuildOccupancyGrid(input, settings);
  EXPECT_NEAR(CastRay(grid, {3.0, 0.6}, {0, 1}, 3).distance_m, 0.6, 0.005);
  EXPECT_NEAR(CastRay(grid, {4.5, 0.6}, {0, 1}, 3).distance_m, 0.3, 0.005);
  EXPECT_NEAR(CastRay(grid, {3.0, 0.6}, {0, -1}, 3).distance_m, 0.6, 0.005);
}

TEST(OccupancyGrid, ARayMeetsANoisyFaceAtItsMiddleNotAtItsNearestPoints) {
  GridInput input = Corridor().Input();
  // The wall at y = 1.2 as a SLAM maps it: its points scatter 4 cm either side.
  constexpr std::array<double, 5> kScatterM = {-0.04, 0.02, 0.0, -0.02, 0.04};
  size_t k = 0;
  for (Eigen::Vector3d& p : input.points_world) {
    if (p.y() == 1.2) p.y() += kScatterM[k++ % kScatterM.size()];
  }
  MappingSettings settings;
  settings.min_points_per_cell = 1;
  const OccupancyGrid grid = BuildOccupancyGrid(input, settings);
  for (const double x : {2.0, 3.0, 4.0})  // the nearest points are 4 cm before the face
    EXPECT_NEAR(CastRay(grid, {x, 0.6}, {0, 1}, 3).distance_m, 0.6, 0.01) << x;
}

// Points where the cameras saw through them, mapped there by a wrong pose: no obstacle. A thin
// pole the cameras saw is one.
TEST(OccupancyGrid, PointsTheCamerasSawThroughAreNoObstacleAPoleTheySawIs) {
  GridInput input = Corridor().Input();
  std::vector<Eigen::Vector3f> end_wall;
  for (double y = 0.03; y < 1.2; y += 0.03)
    for (double z = 0.1; z < 2.0; z += 0.1) end_wall.emplace_back(6.0f, y, z);
  std::vector<Eigen::Vector3f> pole;
  for (double z = 0.1; z < 2.0; z += 0.05) pole.emplace_back(4.5f, 0.9f, z);
  for (FloorView& view : input.views) {
    view.seen_m.insert(view.seen_m.end(), end_wall.begin(), end_wall.end());
    view.seen_m.insert(view.seen_m.end(), pole.begin(), pole.end());
  }
  for (const auto& p : end_wall) input.points_world.push_back(p.cast<double>());
  for (const auto& p : pole) input.points_world.push_back(p.cast<double>());
  // In the middle of the corridor at the cameras' height, on their way to the end wall.
  for (int i = 0; i < 20; ++i)
    input.points_world.emplace_back(3.01 + 0.001 * i, 0.61, 1.0 + 0.02 * i);
  const OccupancyGrid grid = BuildOccupancyGrid(input, MappingSettings{});
  const Eigen::Vector2i ghost = grid.CellOf({3.01, 0.61}), post = grid.CellOf({4.5, 0.9});
  EXPECT_NE(grid.state(ghost.y(), ghost.x()), kOccupied);
  EXPECT_EQ(grid.state(post.y(), post.x()), kOccupied);
  EXPECT_NEAR(CastRay(grid, {3.01, 0.2}, {0, 1}, 3).distance_m, 1.0, 0.01);
}

TEST(Accessibility, MeasuresARouteJudgesItAndNamesTheObjectThatNarrowsIt) {
  GridInput input = Corridor().Input();
  // A bench against the wall, seen (points on its front and top), and a case the map has a
  // volume for but no points of its own: measured by its footprint.
  const size_t bench_first = input.points_world.size();
  for (double x = 2.25; x <= 3.75; x += 0.03) {
    for (double z = 0.1; z <= 0.5; z += 0.05) input.points_world.emplace_back(x, 0.35, z);
  }
  // The cameras see the bench, not the wall and floor it hides.
  for (FloorView& view : input.views) {
    std::erase_if(view.seen_m, [](const Eigen::Vector3f& p) {
      return p.y() < 0.35f && p.z() < 0.5f && p.x() > 2.2f && p.x() < 3.8f;
    });
    for (size_t i = bench_first; i < input.points_world.size(); i += 7)
      view.seen_m.push_back(input.points_world[i].cast<float>());
  }
  ObjectVolume bench = Volume("bench", {3, 0.175, 0.25}, {1.5, 0.35, 0.5});
  bench.id = 0;
  ObjectVolume suitcase = Volume("suitcase", {5, 1.0, 0.3}, {0.4, 0.2, 0.6});
  suitcase.id = 1;
  input.objects = {bench, suitcase};
  const MappingSettings settings;
  const AccessibilityMap map =
      AnalyseAccessibility(input, {{"corridor", {0.3, 0.6}, {5.7, 0.6}}}, settings);
  ASSERT_FALSE(map.passages.empty());
  const PassageReport& route = map.passages.front();
  EXPECT_TRUE(route.declared);
  EXPECT_NEAR(route.clear_width_m, 0.85, 0.02);
  EXPECT_NEAR(route.narrowest_m.x(), 3.0, 0.8);
  const size_t at_suitcase =
      static_cast<size_t>(std::lround((5.0 - 0.3) / 5.4 * (route.widths_m.size() - 1)));
  EXPECT_NEAR(route.widths_m.at(at_suitcase), 0.9, 0.02);
  ASSERT_EQ(route.verdicts.size(), settings.profiles.size());
  EXPECT_EQ(route.verdicts[0].verdict, Verdict::kFail);      // ADA: 850 mm over 1.5 m
  EXPECT_EQ(route.verdicts.back().verdict, Verdict::kPass);  // walker: 800 mm needed
  ASSERT_EQ(route.limiters.size(), 1u);
  EXPECT_EQ(route.limiters[0].object, 0);
  EXPECT_NEAR(route.limiters[0].width_gained_m, 0.05, 0.02);  // then the case limits it, at 0.9 m
  // The corridor itself is found as a passage too, and no turning space fits in it.
  const bool discovered =
      std::any_of(map.passages.begin(), map.passages.end(), [](const PassageReport& p) {
        return !p.declared && p.clear_width_m < 0.9 && p.length_m > 2;
      });
  EXPECT_TRUE(discovered);
  EXPECT_TRUE(map.turning_spaces.empty());
}

TEST(Accessibility, AFringeOfFreeCellsBeyondAWallIsNoPassage) {
  // Stray points 0.35 m behind the south wall, one to a cell: the rays to them make a strip of
  // free cells there, narrow by its clearance, but nothing bounds it on its far side.
  Corridor corridor;
  for (double x = 0.5; x < 5.5; x += 0.25) corridor.points.emplace_back(x, -0.35, 1.0);
  for (MapObservation& view : corridor.views) {
    for (size_t i = corridor.points.size() - 20; i < corridor.points.size(); ++i)
      view.points.push_back({i, corridor.points[i], {0, 0}});
  }
  const MappingSettings settings;
  const AccessibilityMap map = AnalyseAccessibility(corridor.Input(), {}, settings);
  bool corridor_found = false;
  for (const PassageReport& p : map.passages) {
    EXPECT_LT(p.clear_width_m, settings.passage_max_width_m) << p.name;
    corridor_found |= p.clear_width_m > 1.1 && p.clear_width_m < 1.3 && p.length_m > 2;
  }
  EXPECT_TRUE(corridor_found);
}

// Two rooms, each 2.5 x 3 m, and the 0.8 m gap between them at the end of the wall that parts
// them: one passage, the gap. Neither room's corners, where the walls meet, is one.
TEST(Accessibility, TheGapBetweenTwoRoomsIsAPassageTheirCornersAreNot) {
  GridInput input;
  const auto wall = [&](Eigen::Vector2d from, Eigen::Vector2d to) {
    const int steps = static_cast<int>((to - from).norm() / 0.03);
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector2d xy = from + (to - from) * i / steps;
      for (double z = 0.1; z < 2.0; z += 0.1) input.points_world.emplace_back(xy.x(), xy.y(), z);
    }
  };
  wall({0, 0}, {5, 0});
  wall({0, 3}, {5, 3});
  wall({0, 0}, {0, 3});
  wall({5, 0}, {5, 3});
  wall({2.5, 0}, {2.5, 2.2});
  for (double x = 0.05; x < 5; x += 0.1)
    for (double y = 0.05; y < 3; y += 0.1) input.points_world.emplace_back(x, y, 0.0);
  for (const double x : {0.8, 1.6, 3.4, 4.2}) {
    for (const double y : {0.8, 1.5, 2.2}) {
      FloorView view;
      view.camera_m = {x, y, 1.2};
      for (const Eigen::Vector3d& p : input.points_world) {
        // Seen unless the parting wall is in the way.
        const double crossing = (2.5 - x) / (p.x() - x);
        const bool parted = crossing > 0 && crossing < 1 && y + crossing * (p.y() - y) < 2.2;
        if (!parted) view.seen_m.push_back(p.cast<float>());
      }
      input.views.push_back(view);
    }
  }
  input.floor = FitFloor(input.points_world);
  const AccessibilityMap map = AnalyseAccessibility(input, {}, MappingSettings{});
  ASSERT_EQ(map.passages.size(), 1u);
  const PassageReport& gap = map.passages.front();
  // The ray down the parting wall meets it end on: its points along it are a face, the ray
  // stopping at their median a few centimetres in.
  EXPECT_NEAR(gap.clear_width_m, 0.8, 0.08);
  EXPECT_NEAR(gap.narrowest_m.x(), 2.5, 0.15);
  EXPECT_NEAR(gap.narrowest_m.y(), 2.6, 0.15);
}

TEST(Accessibility, FlagsAShelfThatProtrudesOverThePath) {
  GridInput input = Corridor().Input();
  ObjectVolume shelf =
      Volume("tv", {3, 0.2, 1.2}, {1.0, 0.4, 0.3});  // underside 1.05 m, 0.4 m deep
  shelf.id = 3;
  ObjectVolume sign = Volume("tv", {1, 0.04, 1.2}, {0.5, 0.08, 0.3});  // 80 mm: allowed
  sign.id = 4;
  input.objects = {shelf, sign};
  const AccessibilityMap map = AnalyseAccessibility(input, {}, MappingSettings{});
  ASSERT_EQ(map.hazards.size(), 1u);
  EXPECT_EQ(map.hazards[0].object, 3);
  EXPECT_NEAR(map.hazards[0].underside_m, 1.05, 0.01);
  EXPECT_GT(map.hazards[0].protrusion_m, 0.3);
}

TEST(MapExports, WritesEveryFileAndTheReportReadsBack) {
  Corridor corridor;
  SurveyMapper mapper(kCamera, MappingSettings{});
  for (const MapObservation& view : corridor.views) mapper.Add(view);
  std::vector<uint64_t> ids(corridor.points.size());
  std::iota(ids.begin(), ids.end(), 0);
  const SurveyMap map =
      mapper.Finish(corridor.points, ids, {{"corridor", {0.3, 0.6}, {5.7, 0.6}}}, {});
  const auto out = std::filesystem::temp_directory_path() /
                   ("amaius-mapping-test-" + std::to_string(::getpid()));
  WriteSurvey(map, {"test", "groundtruth", "oracle", "2026-01-01T00:00:00Z"}, MappingSettings{},
              out);
  for (const char* file : {"report.json", "map.ply", "floorplan.svg", "floorplan.png",
                           "occupancy.pgm", "occupancy.yaml", "map.geojson"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  const cv::Mat pgm = cv::imread((out / "occupancy.pgm").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(pgm.cols, map.access.grid.width());
  EXPECT_EQ(pgm.rows, map.access.grid.height());
  const std::string report = ReportJson(map, {}, MappingSettings{});
  EXPECT_NE(report.find(R"("schema": "amaius.report/1")"), std::string::npos);
  EXPECT_NE(report.find(R"("name": "corridor")"), std::string::npos);
  std::filesystem::remove_all(out);
}

TEST(MapExports, GeoreferenceTurnsMetresIntoDegrees) {
  MappingSettings settings;
  settings.georeference = true;
  settings.origin_latitude_deg = 45;
  settings.origin_longitude_deg = 10;
  const Eigen::Vector2d north = ToWgs84({0, 1000}, settings);  // 1 km north
  EXPECT_NEAR(north.y() - 45, 1000 / 6378137.0 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(north.x(), 10, 1e-12);
  settings.rotation_deg = 90;  // x points south
  EXPECT_LT(ToWgs84({1000, 0}, settings).y(), 45);
}

}  // namespace
}  // namespace amaius
