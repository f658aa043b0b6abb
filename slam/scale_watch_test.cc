#include "slam/scale_watch.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace amaius::slam {
namespace {

constexpr double kFrameS = 1.0 / 30;

// A drone flying 0.4 m/s along x, the telemetry with 3 cm of noise; the map's path is the true
// one times map_scale(t).
template <typename MapScale>
double FirstContradictionS(MapScale map_scale, double duration_s) {
  ScaleWatch watch;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.03);
  Eigen::Vector3d centre_map = Eigen::Vector3d::Zero();
  std::map<double, Eigen::Vector3d> telemetry;
  for (double t = 0; t < duration_s; t += kFrameS) {
    const Eigen::Vector3d truth(0.4 * t, 0.1 * std::sin(t), 1.2);
    const Eigen::Vector3d step(0.4 * kFrameS, 0.1 * std::cos(t) * kFrameS, 0);
    centre_map += map_scale(t) * step;
    telemetry[t] = truth + Eigen::Vector3d(noise(rng), noise(rng), 0);
    watch.Add(t, centre_map);
    if (watch.Contradicted(telemetry[t] - telemetry.at(watch.window_start_s()))) return t;
  }
  return -1;
}

TEST(ScaleWatch, AMapThatKeepsItsScaleIsNeverContradicted) {
  EXPECT_LT(FirstContradictionS([](double) { return 1.0; }, 60), 0);
  EXPECT_LT(FirstContradictionS([](double) { return 0.7; }, 60), 0);  // 30 % off: still plausible
}

TEST(ScaleWatch, AMapThatStopsMovingIsContradictedWithinTwoSeconds) {
  const double t = FirstContradictionS([](double t_s) { return t_s < 10 ? 1.0 : 0.05; }, 60);
  EXPECT_GT(t, 10);
  EXPECT_LT(t, 12);
}

TEST(ScaleWatch, AMapThatRunsAheadIsContradictedToo) {
  const double t = FirstContradictionS([](double t_s) { return t_s < 10 ? 1.0 : 3.0; }, 60);
  EXPECT_GT(t, 10);
  EXPECT_LT(t, 12);
}

TEST(ScaleWatch, HoveringIsNotJudged) {
  ScaleWatch watch;
  for (double t = 0; t < 10; t += kFrameS) {  // the map wanders 5 cm, the telemetry stays put
    watch.Add(t, Eigen::Vector3d(0.05 * std::sin(t), 0, 0));
    EXPECT_FALSE(watch.Contradicted(Eigen::Vector3d::Zero()));
  }
}

TEST(ScaleWatch, FollowsTheMapsCorrections) {
  ScaleWatch watch;
  double t = 0;
  // The telemetry's displacement over the window: 0.4 m/s for about a second.
  const Eigen::Vector3d telemetry(0.4 * 29 * kFrameS, 0, 0);
  for (; t < 1; t += kFrameS) watch.Add(t, Eigen::Vector3d(0.16 * t, 0, 0));
  EXPECT_TRUE(watch.Contradicted(telemetry));  // the map at 0.4 of the scale
  // The map is scaled by 2.5, to metric: its earlier centres move with it.
  Similarity3 to_metric;
  to_metric.scale = 2.5;
  watch.Transform(to_metric);
  EXPECT_FALSE(watch.Contradicted(telemetry));
  for (; t < 3; t += kFrameS) {
    watch.Add(t, Eigen::Vector3d(0.4 * t, 0, 0));
    EXPECT_FALSE(watch.Contradicted(telemetry));
  }
}

}  // namespace
}  // namespace amaius::slam
