// A metric map's scale drift, corrected with the telemetry once the flight is mapped.
//
// A monocular map keeps its scale only as well as its tracking holds: through a stretch with
// few points (a turn beside a bare wall) the scale can creep, and the two legs either side of
// it then disagree by a factor that no one similarity undoes and that bundle adjustment,
// started from the drifted map, does not reach. A pose graph over the keyframes with a scale
// each (a Sim(3) graph, as ORB-SLAM corrects a loop's drift) keeps the map's relative poses
// between neighbours, lets their scale differ as loosely as they share few points, and fits
// the keyframe centres to the telemetry's displacements between consecutive keyframes and to
// its heights. Each point then follows the keyframe that made it, scaled about it.
#pragma once

#include "slam/bundle_adjustment.h"
#include "slam/map.h"

namespace amaius::slam {

struct ScaleGraphSettings {
  // The map is corrected only when its keyframes' scales span more than this share, the
  // largest over the smallest: on a sound map telemetry noise spreads them a few per cent (at
  // most 5.3 % on the built-in flights), a turn that lost most of its points 10 % and more.
  double min_span = 0.08;
  int iterations = 50;
  double bias_sigma_m_s = 0.01;  // the velocity bias's prior, estimated alongside (0: none)
};

struct ScaleGraphReport {
  int keyframes = 0, displacements = 0;
  double min_scale = 1, max_scale = 1;  // the graph's keyframe scales over their median
  Eigen::Vector2d bias_m_s = Eigen::Vector2d::Zero();  // the velocity bias it estimated
  bool applied = false;
  double ms = 0;  // building and solving the graph, and applying it
};

// The caller holds the map's mutex. Needs the telemetry's displacements; without them the map
// is left as it is.
ScaleGraphReport CorrectScaleDrift(Map& map, const TelemetryTerms& telemetry,
                                   const ScaleGraphSettings& settings = {});

}  // namespace amaius::slam
