#include "sim/trajectory_metrics.h"

#include <gtest/gtest.h>

#include "core/tum_trajectory.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

fs::path Data() {
  const char* env = std::getenv("AMAIUS_DATA");
  return (env != nullptr ? fs::path(env) : fs::path(AMAIUS_DATA_DIR)) / "trajectories";
}

// Known results for ORB-SLAM's monocular keyframes on TUM fr1/xyz (shared data MANIFEST).
TEST(TrajectoryMetrics, ReproducesTheKnownFr1XyzResultWithSim3) {
  const Trajectory truth = ReadTumTrajectory(Data() / "freiburg1_xyz-groundtruth.txt");
  const Trajectory orb = ReadTumTrajectory(Data() / "freiburg1_xyz-ORB_kf_mono.txt");
  const auto result = EvaluateTrajectory(truth, orb, Alignment::kSim3, 0.01, 0, {});
  EXPECT_EQ(result.pairs, 32u);
  EXPECT_NEAR(result.ate_m.rmse * 100, 0.975, 0.005);
  EXPECT_NEAR(result.ground_truth_from_estimate.scale, 1.1056, 5e-5);
}

TEST(TrajectoryMetrics, ReproducesTheKnownFr1XyzResultWithSe3) {
  const Trajectory truth = ReadTumTrajectory(Data() / "freiburg1_xyz-groundtruth.txt");
  const Trajectory orb = ReadTumTrajectory(Data() / "freiburg1_xyz-ORB_kf_mono.txt");
  const auto result = EvaluateTrajectory(truth, orb, Alignment::kSe3, 0.01, 0, {});
  EXPECT_NEAR(result.ate_m.rmse * 100, 2.43, 0.005);
}

Trajectory Circle(double scale, const Eigen::Isometry3d& frame, double t0 = 0) {
  Trajectory trajectory;
  for (int i = 0; i < 100; ++i) {
    const double a = i * 0.1;
    StampedPose pose;
    pose.t_s = t0 + i * 0.1;
    pose.world_from_cam.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    pose.world_from_cam.translation() = Eigen::Vector3d(std::cos(a), std::sin(a), 0.1 * a) * scale;
    pose.world_from_cam = frame * pose.world_from_cam;
    trajectory.push_back(pose);
  }
  return trajectory;
}

TEST(TrajectoryMetrics, AScaledRotatedCopyHasNoErrorAfterSim3) {
  const Trajectory truth = Circle(2.0, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()).toRotationMatrix();
  frame.translation() = Eigen::Vector3d(5, -1, 2);
  const Trajectory estimate = Circle(0.5, frame);
  const auto result = EvaluateTrajectory(truth, estimate, Alignment::kSim3, 0.01, 0, {});
  EXPECT_EQ(result.pairs, 100u);
  EXPECT_NEAR(result.ground_truth_from_estimate.scale, 4.0, 1e-9);
  EXPECT_LT(result.ate_m.max, 1e-9);
  EXPECT_LT(result.rpe_translation_m.max, 1e-9);
  EXPECT_LT(result.rpe_rotation_deg.max, 1e-6);
  // Without scale the error is real.
  EXPECT_GT(EvaluateTrajectory(truth, estimate, Alignment::kSe3, 0.01, 0, {}).ate_m.rmse, 0.5);
}

TEST(TrajectoryMetrics, GravityErrorIsTheTiltBetweenTheWorlds) {
  const Trajectory truth = Circle(1.0, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d yawed = Eigen::Isometry3d::Identity();
  yawed.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT(EvaluateTrajectory(truth, Circle(1.0, yawed), Alignment::kSe3, 0.01, 0, {}).gravity_error_deg, 1e-6);
  Eigen::Isometry3d tilted = Eigen::Isometry3d::Identity();
  tilted.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix() * yawed.linear();
  EXPECT_NEAR(EvaluateTrajectory(truth, Circle(1.0, tilted), Alignment::kSe3, 0.01, 0, {}).gravity_error_deg, 2.0, 1e-6);
}

TEST(TrajectoryMetrics, OffsetShiftsTheEstimateStamps) {
  const Trajectory truth = Circle(1.0, Eigen::Isometry3d::Identity());
  const Trajectory late = Circle(1.0, Eigen::Isometry3d::Identity(), 100.0);
  EXPECT_THROW(EvaluateTrajectory(truth, late, Alignment::kNone, 0.01, 0, {}), std::runtime_error);
  EXPECT_EQ(EvaluateTrajectory(truth, late, Alignment::kNone, 0.01, -100.0, {}).pairs, 100u);
}

TEST(TrajectoryMetrics, AssociationNeverReusesAStamp) {
  Trajectory truth(1), estimate(2);
  truth[0].t_s = 1.0;
  estimate[0].t_s = 1.001;
  estimate[1].t_s = 1.002;
  EXPECT_EQ(AssociateByTime(truth, estimate, 0.01).size(), 1u);
}

TEST(TrajectoryMetrics, RpeOverFramesCountsPairs) {
  const Trajectory truth = Circle(1.0, Eigen::Isometry3d::Identity());
  Trajectory noisy = truth;
  noisy[50].world_from_cam.translation().x() += 0.1;
  const auto result = EvaluateTrajectory(truth, noisy, Alignment::kNone, 0.01, 0,
                                         {.delta = 1, .delta_in_frames = true});
  EXPECT_EQ(result.rpe_translation_m.count, 99u);
  EXPECT_NEAR(result.rpe_translation_m.max, 0.1, 1e-9);
}

TEST(TrajectoryMetrics, SummaryStatistics) {
  const ErrorStats stats = Summarise({3, 1, 2, 4});
  EXPECT_DOUBLE_EQ(stats.mean, 2.5);
  EXPECT_DOUBLE_EQ(stats.median, 2.5);
  EXPECT_DOUBLE_EQ(stats.min, 1);
  EXPECT_DOUBLE_EQ(stats.max, 4);
  EXPECT_DOUBLE_EQ(stats.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(stats.std, std::sqrt(1.25));
}

}  // namespace
}  // namespace amaius
