#include "slam/orb_extractor.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/test_images.h"

namespace amaius::slam {
namespace {

using test_images::Graffiti;

CameraProfile PlainCamera(int width, int height) {
  CameraProfile camera;
  camera.width_px = width;
  camera.height_px = height;
  camera.fx = camera.fy = 500;
  camera.cx = width / 2.0;
  camera.cy = height / 2.0;
  return camera;
}

TEST(OrbExtractor, ExtractsAboutTheRequestedNumberOnEveryLevel) {
  const cv::Mat image = Graffiti();
  OrbSettings settings;
  settings.features = 1000;
  const OrbExtractor orb(settings, PlainCamera(image.cols, image.rows));
  const Features features = orb.Extract(image);
  EXPECT_GT(features.size(), 900u);
  EXPECT_LE(features.size(), 1000u);
  EXPECT_EQ(features.descriptors.rows, static_cast<int>(features.size()));
  EXPECT_EQ(features.descriptors.cols, 32);
  std::vector<int> per_level(8, 0);
  for (int level : features.levels) ++per_level[static_cast<size_t>(level)];
  for (int level = 0; level < 8; ++level)
    EXPECT_GT(per_level[static_cast<size_t>(level)], 0) << level;
  EXPECT_GT(per_level[0], per_level[7]);
}

TEST(OrbExtractor, SpreadsFeaturesOverTheImage) {
  const cv::Mat image = Graffiti();
  const OrbExtractor orb(OrbSettings{}, PlainCamera(image.cols, image.rows));
  const Features features = orb.Extract(image);
  // Every cell of a 4x4 grid holds some features: no clumping on the strongest corners.
  int cells[4][4] = {};
  for (const cv::Point2f& px : features.distorted_px)
    ++cells[std::min(3, static_cast<int>(px.y * 4 / image.rows))]
           [std::min(3, static_cast<int>(px.x * 4 / image.cols))];
  for (auto& row : cells)
    for (int count : row) EXPECT_GT(count, static_cast<int>(features.size()) / 64);
}

TEST(OrbExtractor, DescriptorsMatchUnderRotationAndScale) {
  const cv::Mat image = Graffiti();
  const OrbExtractor orb(OrbSettings{}, PlainCamera(image.cols, image.rows));
  const cv::Mat rotation =
      cv::getRotationMatrix2D(cv::Point2f(image.cols / 2.0f, image.rows / 2.0f), 30, 0.8);
  cv::Mat warped;
  cv::warpAffine(image, warped, rotation, image.size());
  const Features a = orb.Extract(image), b = orb.Extract(warped);
  // Nearest descriptor matches that land where the warp puts them.
  int good = 0, tried = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    int best = -1, best_d = 256;
    for (size_t j = 0; j < b.size(); ++j) {
      const int d = DescriptorDistance(a.descriptors, static_cast<int>(i), b.descriptors,
                                       static_cast<int>(j));
      if (d < best_d) best_d = d, best = static_cast<int>(j);
    }
    if (best_d > 40) continue;
    ++tried;
    const cv::Point2f p = a.distorted_px[i];
    const cv::Point2f expected(
        static_cast<float>(rotation.at<double>(0, 0) * p.x + rotation.at<double>(0, 1) * p.y +
                           rotation.at<double>(0, 2)),
        static_cast<float>(rotation.at<double>(1, 0) * p.x + rotation.at<double>(1, 1) * p.y +
                           rotation.at<double>(1, 2)));
    if (cv::norm(b.distorted_px[static_cast<size_t>(best)] - expected) < 5) ++good;
  }
  EXPECT_GT(tried, 100);
  EXPECT_GT(good, 0.8 * tried);
}

TEST(OrbExtractor, UndistortsKeypoints) {
  CameraProfile camera = PlainCamera(640, 480);
  camera.distortion = {-0.3, 0.1, 0, 0, 0};
  const Undistorter undistorter(camera);
  const auto points = undistorter.Undistort({{320, 240}, {600, 450}});
  EXPECT_NEAR(points[0].x(), 320, 1e-6);  // the centre stays
  EXPECT_NEAR(points[0].y(), 240, 1e-6);
  EXPECT_GT(points[1].x(), 600);  // barrel distortion pulled corners in
  EXPECT_GT(points[1].y(), 450);
  EXPECT_LT(undistorter.min_px().x(), 0);
}

TEST(FeatureGrid, FindsPointsWithinRadiusAndLevels) {
  const std::vector<Eigen::Vector2d> points{{10, 10}, {12, 10}, {50, 50}, {11, 30}};
  const std::vector<int8_t> levels{0, 1, 0, 0};
  const FeatureGrid grid(points, {0, 0}, {100, 100}, 16);
  std::vector<int> found;
  grid.Query(points, levels, {10, 10}, 5, 0, -1, found);
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, (std::vector<int>{0, 1}));
  found.clear();
  grid.Query(points, levels, {10, 10}, 5, 1, 1, found);
  EXPECT_EQ(found, (std::vector<int>{1}));
}

TEST(DescriptorDistance, CountsDifferingBits) {
  uint8_t a[32] = {}, b[32] = {};
  b[0] = 0xff;
  b[31] = 0x01;
  EXPECT_EQ(DescriptorDistance(a, b), 9);
  EXPECT_EQ(DescriptorDistance(a, a), 0);
}

}  // namespace
}  // namespace amaius::slam
