#include "slam/loop_closer.h"

#include <gtest/gtest.h>

#include <random>

#include "slam/test_camera.h"

namespace amaius::slam {
namespace {

using test_camera::kCamera;
using test_camera::Profile;

constexpr int kKeyFrames = 36;  // every 10 degrees of a turn, one a second
constexpr int kRevisitFrom = 32;

// A camera flying a circle of 0.5 m inside a round room (wall at 3 m), looking out. Its track
// drifts (world shift up to 6 cm and 1 degree of yaw by the end); the points each keyframe
// makes are placed with its drift. Tracking keeps to recent points: from keyframe 32 on, the
// points first seen by much older keyframes are seen again as new points (duplicates).
struct DriftedLoop {
  Map map;
  std::vector<KeyFrame*> keyframes;
  std::vector<Eigen::Isometry3d> true_cam_from_world;

  static Eigen::Isometry3d Drift(int k, int keyframes_flown) {
    const double share = static_cast<double>(k) / keyframes_flown;
    Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();
    drift.linear() = Eigen::AngleAxisd(share * M_PI / 180, Eigen::Vector3d::UnitZ()).matrix();
    drift.translation() = share * Eigen::Vector3d(0.06, -0.04, 0);
    return drift;  // drifted world from true world
  }

  explicit DriftedLoop(int keyframes_flown) {
    const OrbExtractor orb(OrbSettings{}, Profile());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI), height(0.3, 2.4);
    std::normal_distribution<double> noise(0, 0.3);
    std::uniform_int_distribution<int> byte(0, 255), bit(0, 255);
    std::vector<Eigen::Vector3d> points(1500);
    std::vector<cv::Mat> descriptors;
    for (Eigen::Vector3d& p : points) {
      const double a = angle(rng);
      p = Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), height(rng));
      cv::Mat d(1, 32, CV_8U);
      for (int b = 0; b < 32; ++b) d.at<uint8_t>(b) = static_cast<uint8_t>(byte(rng));
      descriptors.push_back(d);
    }
    std::vector<int> first_seen(points.size(), -1);
    std::vector<MapPoint*> original(points.size(), nullptr), duplicate(points.size(), nullptr);
    for (int k = 0; k < keyframes_flown; ++k) {
      const double heading = k * 10 * M_PI / 180;
      const Eigen::Vector3d centre(0.5 * std::cos(heading), 0.5 * std::sin(heading), 1.2);
      Eigen::Matrix3d world_from_cam;  // camera z out along the heading, x to the right, y down
      world_from_cam.col(2) = Eigen::Vector3d(std::cos(heading), std::sin(heading), 0);
      world_from_cam.col(1) = -Eigen::Vector3d::UnitZ();
      world_from_cam.col(0) = world_from_cam.col(1).cross(world_from_cam.col(2));
      Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
      truth.linear() = world_from_cam.transpose();
      truth.translation() = -world_from_cam.transpose() * centre;
      true_cam_from_world.push_back(truth);
      auto kf = std::make_unique<KeyFrame>();
      kf->t_s = k;
      kf->cam_from_world = truth * Drift(k, keyframes_flown).inverse();
      std::vector<std::pair<size_t, Eigen::Vector2d>> seen;
      for (size_t j = 0; j < points.size(); ++j) {
        const Eigen::Vector3d p_cam = truth * points[j];
        const Eigen::Vector2d px = kCamera.Project(p_cam);
        if (p_cam.z() > 0.5 && kCamera.InImage(px))
          seen.emplace_back(j, px + Eigen::Vector2d(noise(rng), noise(rng)));
      }
      kf->features.descriptors = cv::Mat(static_cast<int>(seen.size()), 32, CV_8U);
      for (size_t i = 0; i < seen.size(); ++i) {
        const auto& [j, px] = seen[i];
        kf->features.distorted_px.emplace_back(px.x(), px.y());
        kf->features.angles_deg.push_back(0);
        kf->features.points_px.push_back(px);
        kf->features.levels.push_back(0);
        cv::Mat row = kf->features.descriptors.row(static_cast<int>(i));
        descriptors[j].copyTo(row);
        row.at<uint8_t>(bit(rng) % 32) ^= static_cast<uint8_t>(1 << (bit(rng) % 8));
      }
      kf->features.grid = FeatureGrid(kf->features.points_px, {0, 0}, {640, 480}, 32);
      kf->points.assign(seen.size(), nullptr);
      KeyFrame* added = map.AddKeyFrame(std::move(kf));
      keyframes.push_back(added);
      for (size_t i = 0; i < seen.size(); ++i) {
        const size_t j = seen[i].first;
        if (first_seen[j] < 0) first_seen[j] = k;
        const bool old = k >= kRevisitFrom && first_seen[j] < k - 8;
        MapPoint*& point = old ? duplicate[j] : original[j];
        if (point == nullptr) point = map.AddPoint(Drift(k, keyframes_flown) * points[j], added);
        map.AddObservation(point, added, static_cast<int>(i));
      }
    }
    for (KeyFrame* kf : keyframes) map.UpdateConnections(kf);
    for (MapPoint* p : map.Points()) map.UpdatePointAppearance(p, orb);
  }

  double WorstCentreErrorM() const {
    double worst = 0;
    for (size_t k = 0; k < keyframes.size(); ++k)
      worst = std::max(
          worst,
          (keyframes[k]->CentreWorld() - true_cam_from_world[k].inverse().translation()).norm());
    return worst;
  }
};

TEST(CloseLoops, TiesTheEndOfADriftedTurnToItsStartAndFusesTheDuplicates) {
  DriftedLoop loop(kKeyFrames);
  const OrbExtractor orb(OrbSettings{}, Profile());
  const size_t points_before = loop.map.Points().size();
  ASSERT_GT(loop.WorstCentreErrorM(), 0.06);
  ASSERT_FALSE(loop.keyframes.back()->covisibility.count(loop.keyframes.front()));

  const LoopClosureReport report = CloseLoops(loop.map, kCamera, orb, {}, {});
  EXPECT_GE(report.loops, 1);
  EXPECT_GE(report.points_fused, 50);
  EXPECT_GT(report.max_correction_m, 0.03);
  EXPECT_LT(loop.WorstCentreErrorM(), 0.01);
  EXPECT_LT(loop.map.Points().size(), points_before - 50);
  EXPECT_TRUE(loop.keyframes.back()->covisibility.count(loop.keyframes.front()));
}

TEST(CloseLoops, LeavesATrackThatNeverComesBackAsItIs) {
  DriftedLoop loop(kRevisitFrom);  // stops 40 degrees short of its start
  const OrbExtractor orb(OrbSettings{}, Profile());
  const Eigen::Isometry3d last_before = loop.keyframes.back()->cam_from_world;
  const LoopClosureReport report = CloseLoops(loop.map, kCamera, orb, {}, {});
  EXPECT_EQ(report.loops, 0);
  EXPECT_TRUE(loop.keyframes.back()->cam_from_world.isApprox(last_before));
}

}  // namespace
}  // namespace amaius::slam
