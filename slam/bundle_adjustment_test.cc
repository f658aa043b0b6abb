#include "slam/bundle_adjustment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "slam/test_camera.h"

namespace amaius::slam {
namespace {

using test_camera::kCamera;
using test_camera::Profile;

Eigen::Isometry3d Pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  pose.translation() = t;
  return pose;
}

double AngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle();
}

TEST(OptimizePose, RecoversAPerturbedPoseAndFlagsOutliers) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  Map map;
  const Eigen::Isometry3d truth = Pose(0.2, {0.3, 1, 0.1}, {0.2, -0.1, 0.3});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2), depth(3, 8);
  std::normal_distribution<double> noise(0, 0.7);
  TrackingFrame frame;
  const Eigen::Isometry3d world_from_cam = truth.inverse();
  while (frame.points.size() < 200) {
    const Eigen::Vector3d p_cam(u(rng), u(rng), depth(rng));
    const Eigen::Vector2d px = kCamera.Project(p_cam);
    if (!kCamera.InImage(px)) continue;
    MapPoint* point = map.AddPoint(world_from_cam * p_cam, nullptr);
    frame.points.push_back(point);
    const bool outlier = frame.points.size() % 10 == 0;  // 10 % wrong matches
    frame.features.points_px.push_back(
        outlier ? Eigen::Vector2d(u(rng) * 100 + 320, u(rng) * 100 + 240)
                : Eigen::Vector2d(px + Eigen::Vector2d(noise(rng), noise(rng))));
    frame.features.levels.push_back(0);
    frame.outlier.push_back(0);
  }
  frame.cam_from_world = Pose(0.05, {1, 0, 0}, Eigen::Vector3d(0.1, 0.1, -0.1)) * truth;
  const int inliers = OptimizePose(kCamera, orb, frame);
  EXPECT_GE(inliers, 170);
  EXPECT_LE(inliers, 182);
  EXPECT_LT(AngleBetween(frame.cam_from_world, truth), 0.003);
  EXPECT_LT((frame.cam_from_world.translation() - truth.translation()).norm(), 0.02);
  int flagged = 0;
  for (size_t i = 9; i < frame.points.size(); i += 10) flagged += frame.outlier[i];
  EXPECT_GE(flagged, 18);
}

// A frame seeing 150 points at depths [near_m, far_m] from the camera at truth, with 0.5 px
// noise, its pose started 8 cm off.
TrackingFrame FrameSeeing(Map& map, const Eigen::Isometry3d& truth, double near_m, double far_m) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), depth(near_m, far_m);
  std::normal_distribution<double> noise(0, 0.5);
  TrackingFrame frame;
  while (frame.points.size() < 150) {
    const double z = depth(rng);
    const Eigen::Vector3d p_cam(u(rng) * 0.6 * z, u(rng) * 0.45 * z, z);
    const Eigen::Vector2d px = kCamera.Project(p_cam);
    if (!kCamera.InImage(px)) continue;
    frame.points.push_back(map.AddPoint(truth.inverse() * p_cam, nullptr));
    frame.features.points_px.push_back(px + Eigen::Vector2d(noise(rng), noise(rng)));
    frame.features.levels.push_back(0);
    frame.outlier.push_back(0);
  }
  frame.cam_from_world = Pose(0, {1, 0, 0}, Eigen::Vector3d(0.08, 0, 0)) * truth;
  return frame;
}

Eigen::Vector3d Centre(const Eigen::Isometry3d& cam_from_world) {
  return cam_from_world.inverse().translation();
}

TEST(OptimizePose, ACentrePriorHoldsWhatDistantPointsLeaveLoose) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  Map map;
  const Eigen::Isometry3d truth = Pose(0.1, {0, 1, 0}, {0.3, 0.1, -0.2});
  // Points 200-400 m away fix the rotation but hardly the position.
  TrackingFrame loose = FrameSeeing(map, truth, 200, 400);
  TrackingFrame held = loose;
  OptimizePose(kCamera, orb, loose);
  OptimizePose(kCamera, orb, held, CentrePrior{Centre(truth), Eigen::Vector3d::Constant(0.005)});
  EXPECT_GT((Centre(loose.cam_from_world) - Centre(truth)).norm(), 0.02);
  EXPECT_LT((Centre(held.cam_from_world) - Centre(truth)).norm(), 0.005);
  EXPECT_LT(AngleBetween(held.cam_from_world, truth), 0.001);
}

TEST(OptimizePose, NearPointsOutweighAWrongCentrePrior) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  Map map;
  const Eigen::Isometry3d truth = Pose(0.1, {0, 1, 0}, {0.3, 0.1, -0.2});
  TrackingFrame frame = FrameSeeing(map, truth, 1.5, 4);
  // The prior 3 cm off, at 5 mm: 150 points at 1.5-4 m see the pose to about a millimetre.
  OptimizePose(
      kCamera, orb, frame,
      CentrePrior{Centre(truth) + Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d::Constant(0.005)});
  EXPECT_LT((Centre(frame.cam_from_world) - Centre(truth)).norm(), 0.006);
}

TEST(OptimizePose, AHeightPriorHoldsTheHeightAlone) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  Map map;
  const Eigen::Isometry3d truth = Pose(0.1, {0, 1, 0}, {0.3, 0.1, -0.2});
  TrackingFrame frame = FrameSeeing(map, truth, 200, 400);
  frame.cam_from_world.translation() += Eigen::Vector3d(0.05, 0.05, 0.05);
  // Loose in x and y, 5 mm in z: only the centre's height is pinned.
  OptimizePose(kCamera, orb, frame, CentrePrior{Centre(truth), Eigen::Vector3d(10, 10, 0.005)});
  const Eigen::Vector3d error = Centre(frame.cam_from_world) - Centre(truth);
  EXPECT_LT(std::abs(error.z()), 0.005);
  EXPECT_GT(error.head<2>().norm(), 0.02);
}

// One level-0 keypoint per point in each keyframe, exactly where the point projects.
void SetKeypointsWhereThePointsProject(const std::vector<KeyFrame*>& keyframes,
                                       const std::vector<Eigen::Vector3d>& points_world) {
  for (KeyFrame* kf : keyframes) {
    kf->features.descriptors = cv::Mat::zeros(static_cast<int>(points_world.size()), 32, CV_8U);
    kf->features.levels.assign(points_world.size(), 0);
    kf->points.assign(points_world.size(), nullptr);
    for (const Eigen::Vector3d& p : points_world)
      kf->features.points_px.push_back(kCamera.Project(kf->cam_from_world * p));
  }
}

// A metric map's window: 8 keyframes 15 cm apart flying along world x at 1.2-1.3 m, looking
// along x (camera z), and the 300 points ahead that all of them see, observed without noise.
struct LineOfKeyFrames {
  Map map;
  std::vector<KeyFrame*> keyframes;

  // seen_by_first_two: how many of the points the first two keyframes see (all of them
  // see every point when 300).
  explicit LineOfKeyFrames(size_t seen_by_first_two = 300) {
    Eigen::Matrix3d cam_from_world_rotation;  // world x forward, y left, z up
    cam_from_world_rotation << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ahead(3, 6), side(-1.5, 1.5), up(0.2, 2.4);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d centre(0.15 * i, 0.02 * i, 1.2 + 0.1 * std::sin(i));
      auto kf = std::make_unique<KeyFrame>();
      kf->t_s = i;
      kf->cam_from_world.linear() = cam_from_world_rotation;
      kf->cam_from_world.translation() = -cam_from_world_rotation * centre;
      keyframes.push_back(map.AddKeyFrame(std::move(kf)));
    }
    while (points.size() < 300) {
      const Eigen::Vector3d p(ahead(rng), side(rng), up(rng));
      const bool seen_by_all = std::all_of(keyframes.begin(), keyframes.end(), [&](KeyFrame* kf) {
        return kCamera.InImage(kCamera.Project(kf->cam_from_world * p));
      });
      if (seen_by_all) points.push_back(p);
    }
    SetKeypointsWhereThePointsProject(keyframes, points);
    for (size_t i = 0; i < points.size(); ++i) {
      MapPoint* point = map.AddPoint(points[i], keyframes[0]);
      for (size_t k = 0; k < keyframes.size(); ++k)
        if (k >= 2 || i < seen_by_first_two)
          map.AddObservation(point, keyframes[k], static_cast<int>(i));
    }
    for (KeyFrame* kf : keyframes) map.UpdateConnections(kf);
    map.metric = true;
  }

  double Length() const {
    return (keyframes.back()->CentreWorld() - keyframes.front()->CentreWorld()).norm();
  }
};

// A window of six keyframes held by two older ones that share only 10 of its points (too few
// to be its neighbours: they hold still), and heights measured 3 cm above where the images put
// the window: how far local BA moves it up (mean, metres).
double RiseTowardsHeights3cmUp(bool with_heights) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  LineOfKeyFrames line(10);
  std::vector<double> height_m;
  for (KeyFrame* kf : line.keyframes) height_m.push_back(kf->CentreWorld().z());
  TelemetryTerms telemetry;
  if (with_heights)
    telemetry.heights = [&](double t_s) -> std::optional<MeasuredHeight> {
      return MeasuredHeight{height_m[static_cast<size_t>(t_s)] + 0.03, 0.01};
    };
  const BaReport report = LocalBundleAdjustment(line.map, line.keyframes.back(), kCamera, orb,
                                                LocalBaSettings{20, 10.0}, nullptr, telemetry);
  EXPECT_TRUE(report.applied);
  EXPECT_EQ(report.fixed_keyframes, 2);
  EXPECT_EQ(report.heights, with_heights ? 6 : 0);  // one per free keyframe
  double rise_m = 0;
  for (size_t i = 2; i < line.keyframes.size(); ++i)
    rise_m += (line.keyframes[i]->CentreWorld().z() - height_m[i]) / 6;
  return rise_m;
}

TEST(LocalBundleAdjustment, MeasuredHeightsPullTheWindowTheImagesLeaveLoose) {
  EXPECT_LT(std::abs(RiseTowardsHeights3cmUp(false)), 1e-4);  // the images alone: no reason to
  const double rise_m = RiseTowardsHeights3cmUp(true);
  EXPECT_GT(rise_m, 0.015);
  EXPECT_LT(rise_m, 0.03);
}

double HeadingRad(const KeyFrame& kf) {
  const Eigen::Vector3d axis_world = kf.cam_from_world.linear().row(2).transpose();
  return std::atan2(axis_world.y(), axis_world.x());
}

// The same window, and headings measured 1 degree left of where the images turn the window
// (and the two older keyframes too, or not): how far local BA turns it (mean, radians).
double TurnTowardsHeadings1DegreeLeft(bool with_headings, bool older_too) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  LineOfKeyFrames line(10);
  std::vector<double> heading_rad;
  for (KeyFrame* kf : line.keyframes) heading_rad.push_back(HeadingRad(*kf));
  const double one_degree_rad = M_PI / 180;
  TelemetryTerms telemetry;
  if (with_headings)
    telemetry.headings = [&](double t_s) -> std::optional<MeasuredHeading> {
      const auto i = static_cast<size_t>(t_s);
      return MeasuredHeading{heading_rad[i] + (i >= 2 || older_too ? one_degree_rad : 0),
                             0.2 * one_degree_rad};
    };
  const BaReport report = LocalBundleAdjustment(line.map, line.keyframes.back(), kCamera, orb,
                                                LocalBaSettings{20, 10.0}, nullptr, telemetry);
  EXPECT_TRUE(report.applied);
  EXPECT_EQ(report.headings, with_headings ? 8 : 0);  // one per keyframe
  double turn_rad = 0;
  for (size_t i = 2; i < line.keyframes.size(); ++i)
    turn_rad += (HeadingRad(*line.keyframes[i]) - heading_rad[i]) / 6;
  return turn_rad;
}

TEST(LocalBundleAdjustment, MeasuredHeadingsTurnTheWindowTheImagesLeaveLoose) {
  const double one_degree_rad = M_PI / 180;
  EXPECT_LT(std::abs(TurnTowardsHeadings1DegreeLeft(false, false)), 0.01 * one_degree_rad);
  const double turn_rad = TurnTowardsHeadings1DegreeLeft(true, false);
  EXPECT_GT(turn_rad, 0.3 * one_degree_rad);
  EXPECT_LT(turn_rad, 1.0 * one_degree_rad);
  // The same offset everywhere is the map's heading in the attitude's frame, not a turn.
  EXPECT_LT(std::abs(TurnTowardsHeadings1DegreeLeft(true, true)), 0.01 * one_degree_rad);
}

TEST(LocalBundleAdjustment, MeasuredHeightsDoNotRescaleAYoungMap) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  LineOfKeyFrames line;
  const double length_m = line.Length();
  // Heights whose ups and downs are 30 % larger than the map's: with the scale free the window
  // would grow to fit them.
  const double first_height_m = line.keyframes.front()->CentreWorld().z();
  std::vector<double> measured_m;
  for (KeyFrame* kf : line.keyframes)
    measured_m.push_back(first_height_m + 1.3 * (kf->CentreWorld().z() - first_height_m));
  const TelemetryTerms heights{{}, [&](double t_s) -> std::optional<MeasuredHeight> {
                                 return MeasuredHeight{measured_m[static_cast<size_t>(t_s)], 0.005};
                               }};
  const BaReport report = LocalBundleAdjustment(line.map, line.keyframes.back(), kCamera, orb,
                                                LocalBaSettings{20, 10.0}, nullptr, heights);
  EXPECT_TRUE(report.applied);
  EXPECT_EQ(report.fixed_keyframes, 1);
  EXPECT_EQ(report.heights, 0);
  EXPECT_NEAR(line.Length(), length_m, 0.01 * length_m);
}

// Two keyframes and the points between them, with noise on the second pose and the points.
TEST(GlobalBundleAdjustment, ReducesTheReprojectionError) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  Map map;
  const Eigen::Isometry3d pose1 = Eigen::Isometry3d::Identity(),
                          pose2 = Pose(0.05, {0, 1, 0}, {-0.5, 0, 0});
  std::vector<KeyFrame*> keyframes;
  for (const Eigen::Isometry3d& pose : {pose1, pose2}) {
    auto kf = std::make_unique<KeyFrame>();
    kf->cam_from_world = pose;
    keyframes.push_back(map.AddKeyFrame(std::move(kf)));
  }
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.5, 1.5), depth(3, 6);
  std::normal_distribution<double> noise(0, 0.05);
  std::vector<Eigen::Vector3d> truth;
  while (truth.size() < 150) {
    const Eigen::Vector3d p(u(rng), u(rng), depth(rng));
    if (!kCamera.InImage(kCamera.Project(p)) || !kCamera.InImage(kCamera.Project(pose2 * p)))
      continue;
    truth.push_back(p);
  }
  SetKeypointsWhereThePointsProject(keyframes, truth);
  for (size_t i = 0; i < truth.size(); ++i) {
    MapPoint* point =
        map.AddPoint(truth[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), keyframes[0]);
    map.AddObservation(point, keyframes[0], static_cast<int>(i));
    map.AddObservation(point, keyframes[1], static_cast<int>(i));
  }
  keyframes[1]->cam_from_world = Pose(0.01, {1, 0, 0}, {0.02, 0, 0}) * pose2;
  auto rms = [&] {
    double sum = 0;
    int n = 0;
    for (KeyFrame* kf : keyframes)
      for (size_t i = 0; i < kf->points.size(); ++i) {
        sum += (kCamera.Project(kf->cam_from_world * kf->points[i]->position_world) -
                kf->features.points_px[i])
                   .squaredNorm();
        ++n;
      }
    return std::sqrt(sum / n);
  };
  const double before = rms();
  const BaReport report = GlobalBundleAdjustment(map, kCamera, orb, 20);
  EXPECT_TRUE(report.applied);
  EXPECT_GT(before, 2.0);
  EXPECT_LT(rms(), 0.05);
  EXPECT_EQ(keyframes[0]->cam_from_world.translation(), Eigen::Vector3d::Zero());  // held fixed
}

// The line of keyframes, with the telemetry measuring every step 5 % longer than the map has
// it: the images leave a map's scale free, so adjusted whole it takes the telemetry's; without
// it, or on a map not yet metric, it keeps its own.
double LengthAfterTelemetry5PercentLonger(bool with_telemetry, bool metric) {
  const OrbExtractor orb(OrbSettings{}, Profile());
  LineOfKeyFrames line;
  line.map.metric = metric;
  std::vector<Eigen::Vector3d> centre_m;
  for (KeyFrame* kf : line.keyframes) centre_m.push_back(kf->CentreWorld());
  const double length_m = line.Length();
  TelemetryTerms telemetry;
  if (with_telemetry)
    telemetry.displacements = [&](double from_t_s,
                                  double to_t_s) -> std::optional<MeasuredDisplacement> {
      const Eigen::Vector3d step_m =
          centre_m[static_cast<size_t>(to_t_s)] - centre_m[static_cast<size_t>(from_t_s)];
      return MeasuredDisplacement{1.05 * step_m, Eigen::Vector3d::Constant(0.005)};
    };
  const BaReport report = GlobalBundleAdjustment(line.map, kCamera, orb, 20, telemetry);
  EXPECT_TRUE(report.applied);
  EXPECT_EQ(report.displacements, with_telemetry && metric ? 7 : 0);  // one per step
  return line.Length() / length_m;
}

TEST(GlobalBundleAdjustment, TheTelemetrySetsTheScaleOfAMetricMap) {
  EXPECT_NEAR(LengthAfterTelemetry5PercentLonger(false, true), 1.0, 1e-3);
  EXPECT_NEAR(LengthAfterTelemetry5PercentLonger(true, true), 1.05, 0.005);
  EXPECT_NEAR(LengthAfterTelemetry5PercentLonger(true, false), 1.0, 1e-3);
}

}  // namespace
}  // namespace amaius::slam
