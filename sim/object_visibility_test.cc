#include "sim/object_visibility.h"

#include <gtest/gtest.h>

#include "core/settings.h"
#include "sim/distorted_camera.h"
#include "sim/oracle_detector.h"
#include "sim/rasterizer.h"
#include "sim/scene_mesh.h"

namespace amaius {
namespace {

class ViewFixture : public ::testing::Test {
 protected:
  ViewFixture()
      : scene_(LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/narrow_passage.yaml")),
        camera_(LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()))) {}

  // The camera at (x, 0.6, 1.2) looking along +x (yaw 0) or -x.
  std::vector<ObjectView> View(double x, double yaw_rad) {
    Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
    world_from_body.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    world_from_body.translation() = Eigen::Vector3d(x, 0.6, 1.2);
    pose_ = world_from_body * camera_.body_from_cam;
    const DistortedCamera camera(camera_);
    Rasterizer rasterizer(camera.canvas());
    cv::Mat bgr, canvas_depth, depth;
    rasterizer.Render(BuildSceneMesh(scene_, ObjectPhotos(DataDir() / "detection")), pose_.inverse(), bgr,
                      canvas_depth);
    camera.DistortDepth(canvas_depth, depth);
    return ViewObjects(scene_, camera_, pose_, depth);
  }

  Scene scene_;
  CameraProfile camera_;
  Eigen::Isometry3d pose_;
};

TEST_F(ViewFixture, AnObjectAheadIsVisibleInsideItsProjection) {
  const auto views = View(1.0, 0.0);
  const ObjectView& chair = views[0];
  EXPECT_GT(chair.visible_fraction, 0.6);  // its legs below the image
  EXPECT_NEAR(chair.distance_m, (pose_.translation() - Eigen::Vector3d(3.2, 0.225, 0.45)).norm(),
              1e-9);
  // The chair's near top corner on the passage side projects inside the box.
  const Eigen::Vector3d corner = pose_.inverse() * Eigen::Vector3d(2.95, 0.45, 0.9);
  const cv::Point2f pixel(static_cast<float>(camera_.fx * corner.x() / corner.z() + camera_.cx),
                          static_cast<float>(camera_.fy * corner.y() / corner.z() + camera_.cy));
  cv::Rect2f grown = chair.box_px;
  grown.x -= 3, grown.y -= 3, grown.width += 6, grown.height += 6;
  EXPECT_TRUE(grown.contains(pixel)) << chair.box_px << " " << pixel;
}

TEST_F(ViewFixture, AnObjectBehindTheCameraIsNotVisible) {
  const auto views = View(6.5, 0.0);
  EXPECT_EQ(views[0].visible_fraction, 0.0);
  EXPECT_TRUE(views[0].box_px.empty());
}

TEST_F(ViewFixture, AnOccludedObjectIsNotVisible) {
  // A tall cabinet right in front of the camera hides the first chair.
  scene_.objects.push_back({.class_name = "refrigerator", .position_m = {1.8, 0.6}, .size_m = {0.3, 1.1, 2.4}});
  const auto views = View(1.0, 0.0);
  EXPECT_LT(views[0].visible_fraction, 0.05);
  EXPECT_GT(views.back().visible_fraction, 0.0);  // its front, as far as the image reaches
}

TEST_F(ViewFixture, APerfectOracleReportsWhatIsVisible) {
  const auto views = View(1.0, 0.0);
  OracleDetector perfect({.miss_probability = 0, .false_positives_per_frame = 0,
                          .confusion_probability = 0, .box_jitter = 0}, 1);
  const auto detections = perfect.Detect(scene_, views, 7, Timestamp{0}, {960, 720});
  ASSERT_EQ(detections.size(), 3u);  // the chairs and, 7.8 m away, the plant
  EXPECT_EQ(detections[0].class_name, "chair");
  EXPECT_EQ(detections[0].frame_index, 7);
  EXPECT_EQ(detections[0].box_px, views[0].box_px);
  EXPECT_EQ(detections[2].class_name, "potted plant");
  OracleDetector blind({.miss_probability = 1, .false_positives_per_frame = 0}, 1);
  EXPECT_TRUE(blind.Detect(scene_, views, 7, Timestamp{0}, {960, 720}).empty());
}

}  // namespace
}  // namespace amaius
