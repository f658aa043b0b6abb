// Bundle adjustment with Ceres: motion-only pose optimisation for tracking, local BA for the
// local mapper and full BA after initialisation. Poses are cam_from_world as a unit
// quaternion (EigenQuaternionManifold) and a translation; residuals are reprojection errors
// over the keypoint's level sigma under a Huber loss (delta sqrt(5.991), chi-square 95 % for
// 2 degrees of freedom).
#pragma once

#include <atomic>
#include <functional>
#include <optional>

#include "slam/map.h"
#include "slam/pinhole.h"
#include "slam/tracking_frame.h"

namespace amaius::slam {

inline constexpr double kChi2Mono = 5.991;

// Where the drone's own sensors put the camera centre (world frame, metres) and how far off
// that may be, per world axis: a prior that holds the pose where the images alone leave it loose.
struct CentrePrior {
  Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Ones();
};

// Optimises frame.cam_from_world against its matched points in 4 rounds, marking outliers
// in frame.outlier after each. Returns the inliers.
int OptimizePose(const Pinhole& camera, const OrbExtractor& orb, TrackingFrame& frame,
                 const std::optional<CentrePrior>& prior = std::nullopt);

struct LocalBaSettings {
  int max_iterations = 10;
  double max_seconds = 0.3;  // keeps one adjustment from holding up the next keyframe
  bool operator==(const LocalBaSettings&) const = default;
};

// The displacement between two keyframes' camera centres the drone's own sensors measured
// (metric, in the map frame once the map is metric), with its standard deviation.
struct MeasuredDisplacement {
  Eigen::Vector3d displacement_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Ones();
  // The velocity bias (heading frame) taken out of it, and how a different one would move it:
  // by -heading_integral_s * (bias - bias_m_s) horizontally.
  Eigen::Vector2d bias_m_s = Eigen::Vector2d::Zero();
  Eigen::Matrix2d heading_integral_s = Eigen::Matrix2d::Zero();
};
using DisplacementSource =
    std::function<std::optional<MeasuredDisplacement>(double from_t_s, double to_t_s)>;

// The camera centre's height (world z, metres) the drone measured at a time, and its sigma.
struct MeasuredHeight {
  double height_m = 0;
  double sigma_m = 1;
};
using HeightSource = std::function<std::optional<MeasuredHeight>(double t_s)>;

// The camera's heading (its optical axis's bearing in the world's xy plane, radians from x
// towards y) from the drone's attitude at a time, and its sigma.
struct MeasuredHeading {
  double heading_rad = 0;
  double sigma_rad = 1;
};
using HeadingSource = std::function<std::optional<MeasuredHeading>(double t_s)>;

// What the telemetry adds to local BA on a metric map (any may be empty).
struct TelemetryTerms {
  DisplacementSource displacements;
  HeightSource heights;
  HeadingSource headings;
};

struct BaReport {
  int keyframes = 0, fixed_keyframes = 0, points = 0, observations = 0, outliers_removed = 0;
  int displacements = 0;  // telemetry terms between consecutive keyframes
  int heights = 0;        // measured heights of free keyframes
  int headings = 0;       // measured headings of keyframes
  bool applied = false;   // false when the map moved underneath (a scale correction)
};

// Adjusts the keyframe, its covisible neighbours and the points they see; keyframes that see
// those points but are not neighbours hold still. Reads and writes the map under its mutex
// and solves without it. abort stops the solver early (a new keyframe waits). On a metric
// map, displacements (when given) tie consecutive keyframes of the window to what the
// telemetry measured, so the scale cannot drift inside the map, and measured heights hold
// each free keyframe's centre height, so the map cannot drift up or down.
BaReport LocalBundleAdjustment(Map& map, KeyFrame* keyframe, const Pinhole& camera,
                               const OrbExtractor& orb, const LocalBaSettings& settings,
                               const std::atomic<bool>* abort,
                               const TelemetryTerms& telemetry = {});

// Adjusts every keyframe (the first fixed) and point; the caller holds the map mutex. On a
// metric map the telemetry (when given) ties every pair of consecutive keyframes and holds
// each keyframe's height, so drift the images alone cannot see (two legs of a flight that
// never see the same things) is pulled back to what the drone measured.
BaReport GlobalBundleAdjustment(Map& map, const Pinhole& camera, const OrbExtractor& orb,
                                int iterations, const TelemetryTerms& telemetry = {});

}  // namespace amaius::slam
