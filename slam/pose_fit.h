// A frame's pose from its matches alone: PnP RANSAC, then pose optimisation (relocalisation
// and loop detection, where no prediction is trusted).
#pragma once

#include "slam/pinhole.h"
#include "slam/tracking_frame.h"

namespace amaius::slam {

// Fits frame.cam_from_world to frame.points by PnP RANSAC and pose optimisation; the
// outliers are dropped. False when fewer than 15 matches agree (or 10 after optimisation).
bool FitPoseToMatches(const Pinhole& camera, const OrbExtractor& orb, TrackingFrame& frame);

// Drops the matches pose optimisation marked as outliers; returns the inliers left that are
// still in the map.
int DiscardOutliers(TrackingFrame& frame);

}  // namespace amaius::slam
