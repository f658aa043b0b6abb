// Descriptor matching for the SLAM: windowed search for initialisation, projection search
// of map points into frames, brute-force search against a keyframe, epipolar search for
// triangulation and fusion of duplicate points (ORB-SLAM's ORBmatcher, as free functions).
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "slam/map.h"
#include "slam/pinhole.h"
#include "slam/tracking_frame.h"

namespace amaius::slam {

inline constexpr int kHammingHigh = 100;  // projection search
inline constexpr int kHammingLow = 50;    // initialisation, triangulation, fusion

struct MatchContext {
  const Pinhole& camera;
  const OrbExtractor& orb;
};

// For each keypoint of `first`, the index of its match in `second` or -1, searched within
// window_px of predicted_px (the match's place in the previous try; updated). Returns the
// number of matches.
int SearchForInitialisation(const MatchContext& context, const Features& first,
                            const Features& second, std::vector<Eigen::Vector2d>& predicted_px,
                            std::vector<int>& matches, double window_px);

// Projects the points matched in `last` into `frame` (at frame.cam_from_world) and matches
// them within radius_px scaled by the keypoint level.
int SearchByProjection(const MatchContext& context, TrackingFrame& frame, const TrackingFrame& last,
                       double radius_px);

// Projects map points not yet matched in `frame` and matches them; radius_factor scales the
// search radius. Points are skipped when outside the frustum or their scale range.
int SearchByProjection(const MatchContext& context, TrackingFrame& frame,
                       const std::vector<MapPoint*>& points, double radius_factor);

// Brute force with a ratio test between the keyframe's map points and the frame's keypoints;
// fills frame.points. Returns the number of matches.
int SearchByDescriptors(const KeyFrame& keyframe, TrackingFrame& frame, double ratio);

// Pairs (keypoint in kf1, keypoint in kf2) of keypoints without map points that agree
// with the epipolar geometry F21 (x2^T F21 x1 = 0).
std::vector<std::pair<int, int>> SearchForTriangulation(const MatchContext& context,
                                                        const KeyFrame& kf1, const KeyFrame& kf2,
                                                        const Eigen::Matrix3d& F21);

// Projects points into keyframe and merges each with the point already there (the one
// with more observations survives) or adds the observation. Returns the number fused.
int Fuse(const MatchContext& context, Map& map, KeyFrame& keyframe,
         const std::vector<MapPoint*>& points, double radius_factor);

}  // namespace amaius::slam
