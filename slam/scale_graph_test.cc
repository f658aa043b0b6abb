#include "slam/scale_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace amaius::slam {
namespace {

constexpr int kKeyFrames = 40;
constexpr int kDriftFrom = 20, kDriftTo = 25;  // the stretch where the scale crept
constexpr double kStepM = 0.1;                 // between keyframes, one a second

Eigen::Vector3d TrueCentre(int k) { return {kStepM * k, 0, 1.2}; }
const Eigen::Vector3d kPointFromCentreM(0.3, 2.0, -0.4);

// A camera flying along x, looking along y (camera z), its image's down the world's down.
Eigen::Isometry3d CamFromWorld(const Eigen::Vector3d& centre) {
  Eigen::Matrix3d world_from_cam;
  world_from_cam.col(0) = Eigen::Vector3d::UnitX();
  world_from_cam.col(1) = -Eigen::Vector3d::UnitZ();
  world_from_cam.col(2) = Eigen::Vector3d::UnitY();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = world_from_cam.transpose();
  pose.translation() = -world_from_cam.transpose() * centre;
  return pose;
}

// The map of that flight, one point made by each keyframe, whose scale shrank to `drift` (1:
// none) over the keyframes kDriftFrom to kDriftTo, as a monocular map's does through a stretch
// with few points: each keyframe's step and its point's offset are the map's scale there.
struct DriftedLeg {
  Map map;
  std::vector<KeyFrame*> keyframes;
  std::vector<MapPoint*> points;

  explicit DriftedLeg(double drift) {
    Eigen::Vector3d centre = TrueCentre(0);
    for (int k = 0; k < kKeyFrames; ++k) {
      const double scale =
          std::pow(drift, std::clamp(k - kDriftFrom + 1, 0, kDriftTo - kDriftFrom) /
                              static_cast<double>(kDriftTo - kDriftFrom));
      if (k > 0) centre += scale * (TrueCentre(k) - TrueCentre(k - 1));
      auto kf = std::make_unique<KeyFrame>();
      kf->t_s = k;
      kf->cam_from_world = CamFromWorld(centre);
      KeyFrame* added = map.AddKeyFrame(std::move(kf));
      points.push_back(map.AddPoint(centre + scale * kPointFromCentreM, added));
      if (!keyframes.empty()) {
        // Neighbours share many points, but few where the scale crept.
        const int shared = k >= kDriftFrom && k <= kDriftTo ? 30 : 200;
        added->covisibility[keyframes.back()] = shared;
        keyframes.back()->covisibility[added] = shared;
      }
      keyframes.push_back(added);
    }
  }
};

// The drone's sensors, flying along x (its heading): displacements taken with a velocity
// bias of `bias_m_s` forward removed where the true bias is none.
TelemetryTerms TrueTelemetry(double bias_m_s = 0) {
  TelemetryTerms telemetry;
  telemetry.displacements = [bias_m_s](double from_t_s,
                                       double to_t_s) -> std::optional<MeasuredDisplacement> {
    MeasuredDisplacement measured;
    measured.displacement_m = (kStepM - bias_m_s) * (to_t_s - from_t_s) * Eigen::Vector3d::UnitX();
    measured.sigma_m = Eigen::Vector3d::Constant(0.01);
    measured.bias_m_s = Eigen::Vector2d(bias_m_s, 0);
    measured.heading_integral_s = (to_t_s - from_t_s) * Eigen::Matrix2d::Identity();
    return measured;
  };
  telemetry.heights = [](double) -> std::optional<MeasuredHeight> {
    return MeasuredHeight{1.2, 0.02};
  };
  return telemetry;
}

TEST(ScaleGraph, ALegWhoseScaleCreptIsPutBackWhereTheTelemetrySaysItWent) {
  DriftedLeg leg(0.6);
  const ScaleGraphReport report = CorrectScaleDrift(leg.map, TrueTelemetry());
  EXPECT_TRUE(report.applied);
  EXPECT_EQ(report.keyframes, kKeyFrames);
  EXPECT_EQ(report.displacements, kKeyFrames - 1);
  // The second leg is scaled up by about 1 / 0.6 against the first.
  EXPECT_NEAR(report.max_scale / report.min_scale, 1 / 0.6, 0.1);
  // Where the telemetry says, within a few per cent of the way flown (the graph lets the scale
  // change only so fast, so it undoes a little less than the drift); before, the last keyframe
  // was 1.5 m short.
  for (int k = 0; k < kKeyFrames; ++k) {
    const double tolerance_m = 0.01 + 0.04 * kStepM * k;
    EXPECT_LT((leg.keyframes[k]->CentreWorld() - TrueCentre(k)).norm(), tolerance_m)
        << "keyframe " << k;
    // Points made inside the stretch where the scale crept follow the graph's smoother change.
    if (k < kDriftFrom || k > kDriftTo) {
      EXPECT_LT((leg.points[k]->position_world - TrueCentre(k) - kPointFromCentreM).norm(),
                tolerance_m + 0.04 * kPointFromCentreM.norm())
          << "point " << k;
    }
  }
  EXPECT_NEAR(leg.keyframes.back()->scale_correction / leg.keyframes.front()->scale_correction,
              1 / 0.6, 0.1);
  EXPECT_LT(std::abs(report.bias_m_s.norm()), 0.01);
}

// The passage's turn beside a plainer plant left its two legs' scales a tenth apart (Sim(3)
// ATE 22 cm).
TEST(ScaleGraph, AScaleThatCreptByATenthIsPutBackToo) {
  DriftedLeg leg(0.9);
  const ScaleGraphReport report = CorrectScaleDrift(leg.map, TrueTelemetry());
  EXPECT_TRUE(report.applied);
  for (int k = 0; k < kKeyFrames; ++k) {
    EXPECT_LT((leg.keyframes[k]->CentreWorld() - TrueCentre(k)).norm(), 0.01 + 0.02 * kStepM * k)
        << "keyframe " << k;
  }
}

TEST(ScaleGraph, AVelocityBiasTheLiveAlignmentGotWrongIsEstimatedAgain) {
  // A forward bias of 3 cm/s taken out of displacements of 10 cm/s: taken at its word, the
  // flight would be 30 % shorter.
  DriftedLeg leg(0.6);
  const ScaleGraphReport report = CorrectScaleDrift(leg.map, TrueTelemetry(0.03));
  EXPECT_TRUE(report.applied);
  EXPECT_LT(report.bias_m_s.norm(), 0.005);
  EXPECT_LT((leg.keyframes.back()->CentreWorld() - TrueCentre(kKeyFrames - 1)).norm(),
            0.04 * (kKeyFrames - 1) * kStepM);
}

TEST(ScaleGraph, AMapThatKeptItsScaleIsLeftAsItWas) {
  DriftedLeg leg(1.0);
  const Eigen::Isometry3d last_before = leg.keyframes.back()->cam_from_world;
  const ScaleGraphReport report = CorrectScaleDrift(leg.map, TrueTelemetry());
  EXPECT_FALSE(report.applied);
  EXPECT_NEAR(report.min_scale, 1, 0.05);
  EXPECT_NEAR(report.max_scale, 1, 0.05);
  EXPECT_TRUE(leg.keyframes.back()->cam_from_world.isApprox(last_before));
  EXPECT_EQ(leg.keyframes.back()->scale_correction, 1);
}

TEST(ScaleGraph, WithoutTheTelemetrysDisplacementsNothingChanges) {
  DriftedLeg leg(0.6);
  const Eigen::Vector3d point_before = leg.points.back()->position_world;
  const ScaleGraphReport report = CorrectScaleDrift(leg.map, TelemetryTerms{});
  EXPECT_FALSE(report.applied);
  EXPECT_EQ(report.keyframes, 0);
  EXPECT_EQ(leg.points.back()->position_world, point_before);
}

}  // namespace
}  // namespace amaius::slam
