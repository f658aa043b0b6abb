// Loop closure, once a map is complete: a keyframe that sees again what an older keyframe saw,
// with no points shared between them, has drifted from it. Each such pair's relative pose is
// measured (descriptor matches, PnP RANSAC, a projection search, pose optimisation); a pose
// graph over all keyframes spreads the corrections along the trajectory, the points follow
// their keyframes (the measured heights hold the graph's z on a metric map), the duplicates
// the drift made are fused, and a global bundle adjustment settles the whole. The adjustment
// leaves the map's scale and tilt free: a metric map wants aligning with the telemetry after.
#pragma once

#include "slam/bundle_adjustment.h"
#include "slam/map.h"
#include "slam/pinhole.h"

namespace amaius::slam {

struct LoopClosureSettings {
  double min_age_s = 5;                // the older keyframe of a loop at least this much older
  double max_centre_distance_m = 0.6;  // where the drifted trajectory puts the two
  double max_view_angle_deg = 30;      // between their optical axes
  int min_inliers = 40;                // of the measured relative pose
  double max_correction_m = 0.5;       // more is a wrong match, not drift
  double max_correction_deg = 5;
  int bundle_adjustment_iterations = 20;
};

struct LoopClosureReport {
  int loops = 0;  // keyframe pairs tied
  int points_fused = 0;
  double max_correction_m = 0;  // the largest keyframe displacement the pose graph made
  BaReport bundle_adjustment;
};

// Closes the loops of `map` (the caller holds its mutex); the telemetry (either part may be
// empty) holds the pose graph's heights and joins the global adjustment.
LoopClosureReport CloseLoops(Map& map, const Pinhole& camera, const OrbExtractor& orb,
                             const TelemetryTerms& telemetry, const LoopClosureSettings& settings);

}  // namespace amaius::slam
