#include "slam/telemetry_alignment.h"

#include <gtest/gtest.h>

#include <random>

namespace amaius::slam {
namespace {

// Body frame FLU; the camera looks forward (OpenCV axes: x right, y down, z forward).
Eigen::Matrix3d BodyFromCam() {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return r;
}

struct Flight {
  std::vector<TelemetrySample> telemetry;
  std::vector<KeyframePose> keyframes;  // in a SLAM frame: rotated, scaled and shifted
};

constexpr double kRadiusM = 1.5, kSpeedM_s = 0.3;

// The drone of MakeFlight goes round a loop at 0.3 m/s on average, 0.15 m/s faster or slower.
double PathAngle(double t_s) { return (kSpeedM_s * t_s + 0.3 * std::sin(0.5 * t_s)) / kRadiusM; }
double Speed(double t_s) { return kSpeedM_s + 0.15 * std::cos(0.5 * t_s); }

// Where the drone of MakeFlight is at t_s (frame T, which starts under it).
Eigen::Vector3d TruePosition(double t_s) {
  const double angle = PathAngle(t_s);
  return {kRadiusM * std::sin(angle), kRadiusM * (1 - std::cos(angle)), 1.2 + 0.1 * std::sin(t_s)};
}

struct FlightLook {
  double facing_rad = 0;  // heading against the path's direction (pi/2: facing the loop's centre)
  double look_around_rad = 0;  // amplitude of a slow swing of the heading about it
};

// A drone flying the loop; its velocity sensor has a constant bias in its heading frame
// (forward, left). The SLAM sees it at 1/scale in a frame turned by slam_from_world.
Flight MakeFlight(double scale, const Eigen::Matrix3d& slam_from_world,
                  const Eigen::Vector2d& bias_m_s, double noise_m_s, const FlightLook& look = {}) {
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0, noise_m_s);
  Flight flight;
  for (double t = 0; t <= 40; t += 0.1) {
    const double off_path = look.facing_rad + look.look_around_rad * std::sin(0.25 * t);
    const double yaw = PathAngle(t) + off_path;
    TelemetrySample s;
    s.t = FromSeconds(t);
    s.velocity_forward_m_s = Speed(t) * std::cos(off_path) + bias_m_s.x() + noise(rng);
    s.velocity_left_m_s = -Speed(t) * std::sin(off_path) + bias_m_s.y() + noise(rng);
    s.velocity_up_m_s = 0.1 * std::cos(t);
    s.height_m = 1.2 + 0.1 * std::sin(t);
    s.yaw_rad = yaw;
    flight.telemetry.push_back(s);
    if (std::fmod(t + 1e-9, 0.5) < 0.1) {
      const Eigen::Vector3d position = TruePosition(t);
      const Eigen::Matrix3d world_from_cam =
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * BodyFromCam();
      KeyframePose kf;
      kf.t_s = t;
      kf.world_from_cam.linear() = slam_from_world * world_from_cam;
      kf.world_from_cam.translation() =
          slam_from_world * (position - Eigen::Vector3d(0, 0, 1.2)) / scale;
      flight.keyframes.push_back(kf);
    }
  }
  return flight;
}

TEST(TelemetryAlignment, RecoversScaleAndGravityOverAWindow) {
  const Eigen::Matrix3d slam_from_world =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  const Flight flight = MakeFlight(4.0, slam_from_world, {0.012, -0.008}, 0.03, {0, 0.6});
  TelemetryTrack track;
  for (const auto& s : flight.telemetry) track.Add(s);
  const auto estimate = EstimateWindowAlignment(flight.keyframes, track, BodyFromCam(), {});
  ASSERT_TRUE(estimate);
  EXPECT_NEAR(estimate->world_T_from_slam.scale, 4.0, 0.06);
  EXPECT_LT(estimate->scale_sigma, 0.04);
  EXPECT_GT(estimate->scale_sigma, 0);
  // The map's z lands on the vertical.
  const Eigen::Vector3d up =
      estimate->world_T_from_slam.rotation * slam_from_world * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up.z())) * 180 / M_PI, 0.5);
  EXPECT_NEAR(estimate->velocity_bias_m_s.x(), 0.012, 0.006);
  EXPECT_NEAR(estimate->velocity_bias_m_s.y(), -0.008, 0.006);
}

// Facing the loop's centre, the drone moves sideways all along: a bias of its sideways velocity
// lengthens or shortens every displacement alike, which a bias in the world frame cannot
// describe and the scale would take up (5 % here).
TEST(TelemetryAlignment, ABiasThatTurnsWithTheDroneIsNotTakenForScale) {
  const Flight flight =
      MakeFlight(4.0, Eigen::Matrix3d::Identity(), {0, 0.015}, 0.03, {M_PI / 2, 0});
  TelemetryTrack track;
  for (const auto& s : flight.telemetry) track.Add(s);
  const auto estimate = EstimateWindowAlignment(flight.keyframes, track, BodyFromCam(), {});
  ASSERT_TRUE(estimate);
  EXPECT_NEAR(estimate->world_T_from_slam.scale, 4.0, 0.04);
  EXPECT_NEAR(estimate->velocity_bias_m_s.y(), 0.015, 0.005);
}

// The frames arrive 0.15 s after the telemetry of their moment: each keyframe is stamped that
// much late. The drone faces the loop's centre and flies sideways, speeding up and slowing down;
// read at the keyframes' stamps, the telemetry is of moments 0.15 s on, and the scale comes out
// 1 % short. The search finds the delay, and the scale with it.
TEST(TelemetryAlignment, TheVideosDelayBehindTheTelemetryIsFoundWithTheScale) {
  constexpr double kDelayS = 0.15;
  Flight flight = MakeFlight(4.0, Eigen::Matrix3d::Identity(), {0, 0}, 0.01, {M_PI / 2, 0});
  for (KeyframePose& kf : flight.keyframes) kf.t_s += kDelayS;
  TelemetryTrack track;
  for (const auto& s : flight.telemetry) track.Add(s);
  const auto unaware = EstimateWindowAlignment(flight.keyframes, track, BodyFromCam(), {});
  ASSERT_TRUE(unaware);
  EXPECT_DOUBLE_EQ(unaware->video_delay_s, 0);
  EXPECT_LT(unaware->world_T_from_slam.scale, 4.0 * 0.993);

  AlignmentSettings searching;
  searching.video_delay_search_s = 0.3;
  const auto found = EstimateWindowAlignment(flight.keyframes, track, BodyFromCam(), searching);
  ASSERT_TRUE(found);
  EXPECT_NEAR(found->video_delay_s, kDelayS, 0.01);
  EXPECT_NEAR(found->world_T_from_slam.scale, 4.0, 0.01);

  // A track told the delay reads the telemetry of each keyframe's moment, and a search from
  // there stays.
  track.SetVideoDelay(kDelayS);
  EXPECT_NEAR(track.PositionAt(10 + kDelayS)->y(), TruePosition(10).y(), 0.02);
  const auto told = EstimateWindowAlignment(flight.keyframes, track, BodyFromCam(), {});
  ASSERT_TRUE(told);
  EXPECT_NEAR(told->world_T_from_slam.scale, 4.0, 0.01);
  const auto again = EstimateWindowAlignment(flight.keyframes, track, BodyFromCam(), searching);
  ASSERT_TRUE(again);
  EXPECT_NEAR(again->video_delay_s, kDelayS, 0.01);
}

// The flight's telemetry with 2 s of a gust from gust_s: 10 cm/s forward that the images do not
// see, so the dead reckoning drifts 20 cm.
TelemetryTrack TrackWithAGust(const Flight& flight, double gust_s) {
  TelemetryTrack track;
  for (TelemetrySample s : flight.telemetry) {
    const double t_s = ToSeconds(s.t);
    if (t_s >= gust_s && t_s < gust_s + 2) s.velocity_forward_m_s += 0.1;
    track.Add(s);
  }
  return track;
}

std::vector<KeyframePose> KeyFramesFrom(const Flight& flight, double from_s) {
  std::vector<KeyframePose> later;
  for (const KeyframePose& kf : flight.keyframes)
    if (kf.t_s >= from_s) later.push_back(kf);
  return later;
}

// A later map of the flight, after the dead reckoning drifted 20 cm (a gust, not a bias):
// anchored at where the earlier map left the camera, it lands where the drone is.
TEST(TelemetryAlignment, AnAnchorPlacesALaterMapWhereTheEarlierOneLeftOff) {
  const Flight flight = MakeFlight(2.0, Eigen::Matrix3d::Identity(), {0, 0}, 0);
  const TelemetryTrack track = TrackWithAGust(flight, 5);
  const std::vector<KeyframePose> later = KeyFramesFrom(flight, 20);
  auto worst_error_m = [&](const AlignmentSettings& settings) {
    const auto estimate = EstimateWindowAlignment(later, track, BodyFromCam(), settings);
    EXPECT_TRUE(estimate);
    double worst = 0;
    for (const KeyframePose& kf : later)
      worst = std::max(worst, (estimate->world_T_from_slam * kf.world_from_cam.translation() -
                               TruePosition(kf.t_s))
                                  .norm());
    return worst;
  };
  EXPECT_GT(worst_error_m({}), 0.15);
  AlignmentSettings anchored;
  anchored.anchor = AlignmentAnchor{19.5, TruePosition(19.5)};
  EXPECT_LT(worst_error_m(anchored), 0.02);
}

// The dead reckoning drifts 20 cm (a gust) late in the later map: its first keyframes, next to
// the anchor, stay near where the drone was rather than moving a third of the way with it.
TEST(TelemetryAlignment, AnAnchoredMapTrustsTheDeadReckoningNearTheAnchorMost) {
  const Flight flight = MakeFlight(2.0, Eigen::Matrix3d::Identity(), {0, 0}, 0);
  const TelemetryTrack track = TrackWithAGust(flight, 32);
  const std::vector<KeyframePose> later = KeyFramesFrom(flight, 20);
  AlignmentSettings anchored;
  anchored.anchor = AlignmentAnchor{19.5, TruePosition(19.5)};
  const auto estimate = EstimateWindowAlignment(later, track, BodyFromCam(), anchored);
  ASSERT_TRUE(estimate);
  for (const KeyframePose& kf : later) {
    if (kf.t_s >= 25) continue;
    const Eigen::Vector3d error_m =
        estimate->world_T_from_slam * kf.world_from_cam.translation() - TruePosition(kf.t_s);
    EXPECT_LT(error_m.norm(), 0.04) << kf.t_s;  // 6.7 cm with every keyframe alike
  }
}

TEST(TelemetryAlignment, NeedsMotion) {
  Flight flight = MakeFlight(2.0, Eigen::Matrix3d::Identity(), {0, 0}, 0);
  TelemetryTrack track;
  for (auto s : flight.telemetry) {
    s.velocity_forward_m_s = s.velocity_left_m_s = 0;
    s.height_m = 1.2;
    track.Add(s);
  }
  EXPECT_FALSE(EstimateWindowAlignment(flight.keyframes, track, BodyFromCam(), {}));
}

TEST(TelemetryAlignment, PaperModeUsesTwoKeyframes) {
  const Flight flight = MakeFlight(3.0, Eigen::Matrix3d::Identity(), {0, 0}, 0);
  TelemetryTrack track;
  for (const auto& s : flight.telemetry) track.Add(s);
  const auto estimate =
      EstimateFromTwoKeyframes(flight.keyframes[2], flight.keyframes[8], track, BodyFromCam());
  ASSERT_TRUE(estimate);
  EXPECT_NEAR(estimate->world_T_from_slam.scale, 3.0, 0.1);
}

TEST(TelemetryTrack, IntegratesVelocityAndKeepsHeight) {
  TelemetryTrack track;
  for (int i = 0; i <= 10; ++i) {
    TelemetrySample s;
    s.t = FromSeconds(i * 0.1);
    s.velocity_forward_m_s = 1.0;
    s.yaw_rad = M_PI / 2;  // facing +y
    s.height_m = 2.0;
    track.Add(s);
  }
  const auto p = track.PositionAt(1.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 0, 1e-9);
  EXPECT_NEAR(p->y(), 1.0, 1e-9);
  EXPECT_NEAR(p->z(), 2.0, 1e-9);
  EXPECT_FALSE(track.PositionAt(1.5));
  EXPECT_TRUE(track.RotationNear(1.3, 0.5));
  EXPECT_FALSE(track.RotationNear(1.8, 0.5));
  const auto ahead = track.PositionNear(1.3, 0.5);  // a frame ahead of the telemetry
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(ahead->y(), 1.3, 1e-9);
  EXPECT_NEAR(ahead->z(), 2.0, 1e-9);
  EXPECT_NEAR(track.PositionNear(0.55, 0.5)->y(), 0.55, 1e-9);
  EXPECT_FALSE(track.PositionNear(1.8, 0.5));
  // A forward bias of 0.1 m/s, taken off: the drone went 0.9 m along +y by 1 s, 1.17 m by 1.3 s.
  const Eigen::Vector2d bias(0.1, 0);
  EXPECT_NEAR(track.PositionAt(1.0, bias)->y(), 0.9, 1e-9);
  EXPECT_NEAR(track.PositionNear(1.3, 0.5, bias)->y(), 1.17, 1e-9);
  EXPECT_NEAR(track.HeadingIntegralAt(1.0)->col(0).y(), 1.0, 1e-9);
}

TEST(TelemetryTrack, GivesTheCameraPositionAsTheDroneTurns) {
  TelemetryTrack track(Eigen::Vector3d(0.04, 0, 0.01));  // the lens 4 cm ahead, 1 cm up
  for (int i = 0; i <= 10; ++i) {
    TelemetrySample s;
    s.t = FromSeconds(i * 0.1);
    s.yaw_rad = i * 0.1 * M_PI;  // turning on the spot, half a turn in 1 s
    s.height_m = 1.0;
    track.Add(s);
  }
  const auto start = track.PositionAt(0.0), end = track.PositionAt(1.0);
  ASSERT_TRUE(start && end);
  EXPECT_NEAR((*end - *start).x(), -0.08, 1e-9);
  EXPECT_NEAR((*end - *start).y(), 0, 1e-9);
  EXPECT_NEAR(end->z(), 1.01, 1e-9);
}

}  // namespace
}  // namespace amaius::slam
