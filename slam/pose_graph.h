// What the keyframe pose graphs (the loop closer's, the scale graph's) share: each keyframe's
// pose as parameters (cam_from_world: a quaternion x y z w and a translation), the measured
// heights, the solve with the origin held, and the keyframe each point moves with.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <functional>
#include <unordered_map>
#include <vector>

#include "slam/bundle_adjustment.h"
#include "slam/map.h"

namespace amaius::slam {

struct PoseParameters {
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
  Eigen::Isometry3d CamFromWorld() const;
};
using KeyFramePoses = std::unordered_map<KeyFrame*, PoseParameters>;

KeyFramePoses PosesOf(const std::vector<KeyFrame*>& keyframes);

// The edges of a keyframe pose graph: each keyframe (in time order) to the one before it,
// `shared` the points they share (0: none, two maps joined across a loss), and to each older
// keyframe it shares 100 or more points with.
using PoseGraphEdge = std::function<void(KeyFrame* older, KeyFrame* newer, int shared)>;
void ForEachPoseGraphEdge(const std::vector<KeyFrame*>& keyframes, const PoseGraphEdge& visit);

// How loosely two keyframes sharing no points are tied: as the dead reckoning knows their
// displacement, and no tighter than sigma_m.
double UnsharedSigmaM(const TelemetryTerms& telemetry, const KeyFrame& older, const KeyFrame& newer,
                      double sigma_m);

// Holds each keyframe but the origin to its measured height (Huber at 3 sigma, as in BA), in
// the keyframes' order (the solution depends on it in its last bits).
void AddHeightTerms(ceres::Problem& problem, const std::vector<KeyFrame*>& keyframes,
                    KeyFramePoses& poses, KeyFrame* origin, const HeightSource& heights);

// Solves the graph (the problem must not own its manifolds), the origin's pose held.
void SolvePoseGraph(ceres::Problem& problem, KeyFramePoses& poses, KeyFrame* origin,
                    int iterations);

// The keyframe a point moves with: the one that made it, or else its first one left; nullptr
// when neither is among the poses.
KeyFrame* AnchorOf(const MapPoint& point, const KeyFramePoses& poses);

}  // namespace amaius::slam
