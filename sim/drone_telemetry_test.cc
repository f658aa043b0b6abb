#include "sim/drone_telemetry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/scene.h"

namespace amaius {
namespace {

Flight OfficeFlight() {
  const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/office_corridor.yaml");
  return Flight(scene.flight, scene.wobble, 3);
}

// Dead reckoning: telemetry velocities rotated by the reported yaw into the world, integrated
// over the arrival stamps.
Eigen::Vector3d Integrate(const std::vector<TelemetrySample>& samples, double from_s, double to_s) {
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
  for (size_t i = 0; i + 1 < samples.size(); ++i) {
    const double t0 = ToSeconds(samples[i].t), t1 = ToSeconds(samples[i + 1].t);
    if (t0 < from_s || t1 > to_s) continue;
    const TelemetrySample& s = samples[i];
    const Eigen::Vector3d body(s.velocity_forward_m_s, s.velocity_left_m_s, s.velocity_up_m_s);
    displacement += Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()) * body * (t1 - t0);
  }
  return displacement;
}

TEST(DroneTelemetry, TelloVelocitiesIntegrateToTheTrueDisplacementWithinTheirQuantisation) {
  const Flight flight = OfficeFlight();
  const TelemetryNoise exact{0, 0, 0, 0, 0};
  const auto samples = SimulateTelemetry(flight, Drone::kTello, exact, flight.duration_s(), 1);
  ASSERT_NEAR(static_cast<double>(samples.size()), flight.duration_s() * 10, 1.5);
  for (double start = 0; start + 5 <= flight.duration_s(); start += 5) {
    const Eigen::Vector3d truth = flight.At(start + 5).world_from_body.translation() -
                                  flight.At(start).world_from_body.translation();
    const Eigen::Vector3d estimate = Integrate(samples, start, start + 5);
    // Each velocity is off by at most half a dm/s: 0.05 m/s over 5 s, plus the step's slack.
    EXPECT_LT((estimate - truth).head<2>().norm(), 0.05 * 5 * std::sqrt(2.0) + 0.05) << "from " << start << " s";
  }
}

TEST(DroneTelemetry, TelloReportsWholeDecimetresDegreesAndCentimetres) {
  const Flight flight = OfficeFlight();
  for (const TelemetrySample& s : SimulateTelemetry(flight, Drone::kTello, {}, 10, 2)) {
    EXPECT_NEAR(s.velocity_forward_m_s * 10, std::round(s.velocity_forward_m_s * 10), 1e-9);
    EXPECT_NEAR(s.yaw_rad * 180 / M_PI, std::round(s.yaw_rad * 180 / M_PI), 1e-9);
    EXPECT_NEAR(s.height_m * 100, std::round(s.height_m * 100), 1e-9);
    ASSERT_TRUE(s.range_m);
    EXPECT_GE(*s.range_m, s.height_m - 0.05);  // a tilted beam reaches the floor further away
  }
}

TEST(DroneTelemetry, HeightFollowsTheFlightAndStampsJitterLate) {
  const Flight flight = OfficeFlight();
  const auto samples = SimulateTelemetry(flight, Drone::kBebop, {.stamp_jitter_s = 0.004}, 20, 4);
  ASSERT_NEAR(static_cast<double>(samples.size()), 20 * 5, 1.5);
  for (size_t k = 0; k < samples.size(); ++k) {
    const double nominal = k * 0.2;
    EXPECT_GE(ToSeconds(samples[k].t), nominal);
    EXPECT_LT(ToSeconds(samples[k].t), nominal + 0.1);
    EXPECT_NEAR(samples[k].height_m, flight.At(nominal).world_from_body.translation().z(), 0.05);
    EXPECT_FALSE(samples[k].range_m);  // the Bebop has no time-of-flight sensor
  }
}

TEST(DroneTelemetry, TheSameSeedGivesTheSameFlightAndTelemetry) {
  const Flight flight = OfficeFlight();
  const auto a = SimulateTelemetry(flight, Drone::kTello, {}, 10, 9);
  const auto b = SimulateTelemetry(OfficeFlight(), Drone::kTello, {}, 10, 9);
  const auto c = SimulateTelemetry(flight, Drone::kTello, {}, 10, 10);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_EQ(a[i].velocity_forward_m_s, b[i].velocity_forward_m_s);
    differs = differs || a[i].t != c[i].t;
  }
  EXPECT_TRUE(differs);
}

TEST(Flight, VisitsTheWaypointsAndTiltsToAccelerate) {
  const Flight flight({{.position_m = {0, 0, 1}, .hover_s = 1},
                       {.position_m = {4, 0, 1}, .speed_m_s = 0.5, .hover_s = 1}},
                      Wobble{0, 0, 0}, 1);
  EXPECT_NEAR(flight.duration_s(), 1 + 8 + 1, 1e-9);
  EXPECT_TRUE(flight.At(0.5).world_from_body.translation().isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_TRUE(flight.At(9.5).world_from_body.translation().isApprox(Eigen::Vector3d(4, 0, 1)));
  EXPECT_GT(flight.At(2.0).pitch_rad, 0.0);  // speeding up: nose down
  EXPECT_LT(flight.At(8.0).pitch_rad, 0.0);  // slowing down: nose up
  EXPECT_NEAR(flight.At(5.0).velocity_world_m_s.x(), 0.5 * M_PI / 2, 1e-3);  // eased peak speed
}

}  // namespace
}  // namespace amaius
