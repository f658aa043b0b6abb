#include "daemon/tracked_views.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

const CameraProfile kCamera{
    "test", 960, 720, 900, 900, 480, 360, {}, Eigen::Isometry3d::Identity()};

// A camera at (x, 0, 1) looking along the world x axis (OpenCV axes: x right, y down).
Eigen::Isometry3d LookingAlongXFrom(double x_m) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  pose.translation() = Eigen::Vector3d(x_m, 0, 1);
  return pose;
}

// A floor and a chair-sized block 3 m along x, seen by cameras flying toward it. Each view
// also lists twice as many points as it sees that the map culled since: they are not in the
// snapshot.
struct ChairAhead {
  slam::MapSnapshot snapshot;
  Trajectory frames;
  ViewList views;
  std::map<int64_t, std::vector<Detection>> detections;

  ChairAhead() {
    uint64_t id = 0;
    for (double x = 0.5; x <= 5; x += 0.1) {
      for (double y = -1.5; y <= 1.5; y += 0.1) snapshot.points.push_back({id++, {x, y, 0}, 3});
    }
    for (double y = -0.25; y <= 0.25; y += 0.05) {
      for (double z = 0.05; z <= 0.9; z += 0.05) snapshot.points.push_back({id++, {2.75, y, z}, 3});
      for (double x = 2.75; x <= 3.25; x += 0.05) snapshot.points.push_back({id++, {x, y, 0.9}, 3});
    }
    const uint64_t culled = 100000;
    for (int i = 0; i < 20; ++i) {
      const double t_s = i / 10.0;
      const Eigen::Isometry3d world_from_cam = LookingAlongXFrom(0.05 * i);
      frames.push_back({t_s, world_from_cam});
      auto view = std::make_shared<TrackedView>();
      view->index = i;
      view->t_s = t_s;
      cv::Rect2f chair_px;
      for (const auto& p : snapshot.points) {
        const Eigen::Vector3d c = world_from_cam.inverse() * p.position_world;
        const Eigen::Vector2f pixel(static_cast<float>(kCamera.fx * c.x() / c.z() + kCamera.cx),
                                    static_cast<float>(kCamera.fy * c.y() / c.z() + kCamera.cy));
        if (c.z() < 0.1 || pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= kCamera.width_px ||
            pixel.y() >= kCamera.height_px)
          continue;
        view->points.emplace_back(p.id, pixel);
        if (p.position_world.z() > 0) chair_px |= cv::Rect2f(pixel.x(), pixel.y(), 1, 1);
      }
      for (size_t k = 0, seen = view->points.size(); k < 2 * seen; ++k)
        view->points.emplace_back(culled + static_cast<uint64_t>(i) * 10000 + k,
                                  Eigen::Vector2f(1, 1));
      Detection chair;
      chair.frame_index = i;
      chair.class_name = "chair";
      chair.confidence = 0.8f;
      chair.box_px = chair_px;
      detections[i] = {chair};
      views.push_back(view);
    }
  }
};

TEST(TrackedViews, AViewWhosePointsTheMapMostlyCulledStillPlacesItsDetections) {
  const ChairAhead scene;
  const ViewMapping mapped =
      MapTrackedViews(scene.views, scene.detections, scene.snapshot, scene.frames,
                      Eigen::Isometry3d::Identity(), kCamera, MappingSettings{}, {}, {});
  EXPECT_EQ(mapped.views_skipped, 0);
  EXPECT_EQ(mapped.map.frames, 20);
  ASSERT_EQ(mapped.map.objects().objects.size(), 1u);
  const ObjectVolume& chair = mapped.map.objects().objects.front();
  EXPECT_EQ(chair.class_name, "chair");
  EXPECT_NEAR(chair.box.centre_m.x(), 3.0, 0.3);
  EXPECT_NEAR(chair.box.centre_m.y(), 0.0, 0.05);
}

TEST(TrackedViews, AViewWithoutAPoseIsSkippedAndAFramePlacedAgainCountsOnce) {
  ChairAhead scene;
  scene.frames.erase(scene.frames.begin() + 3);  // its map was discarded
  // Frame 5 placed again, last as a frame the trajectory no longer holds: its last placement
  // counts, not its first.
  auto again = std::make_shared<TrackedView>(*scene.views[5]);
  again->t_s = 99;
  scene.views.push_back(again);
  const ViewMapping mapped =
      MapTrackedViews(scene.views, scene.detections, scene.snapshot, scene.frames,
                      Eigen::Isometry3d::Identity(), kCamera, MappingSettings{}, {}, {});
  EXPECT_EQ(mapped.views_skipped, 2);
  EXPECT_EQ(mapped.map.frames, 18);
}

}  // namespace
}  // namespace amaius
