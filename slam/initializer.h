// Monocular initialisation from two frames (ORB-SLAM, Mur-Artal et al. 2015, §IV): a
// homography and an essential matrix (scored as the fundamental matrix) estimated in
// parallel with RANSAC, the model chosen by
// the ratio of their scores, motion recovered from it and accepted only with a clear winner
// among the motion hypotheses, enough parallax and enough triangulated points. Where the
// drone's attitude gives the rotation between the views, only the motions that agree with it
// compete: a plane seen from two views has two motions that explain it equally well.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "slam/pinhole.h"

namespace amaius::slam {

struct InitialiserSettings {
  int min_matches = 100;
  int min_triangulated = 50;
  double min_parallax_deg = 1.0;
  double homography_ratio = 0.40;  // choose H when S_H / (S_H + S_F) exceeds it
  int ransac_iterations = 200;
  bool operator==(const InitialiserSettings&) const = default;
};

struct TwoViewReconstruction {
  Eigen::Isometry3d cam2_from_cam1 = Eigen::Isometry3d::Identity();  // |t| = 1
  std::vector<std::optional<Eigen::Vector3d>> points_cam1;  // per match; nullopt when rejected
  int triangulated = 0;
  double parallax_deg = 0;
  bool from_homography = false;
};

// Why the last attempt failed, for logs and tests.
struct InitialisationOutcome {
  std::optional<TwoViewReconstruction> reconstruction;
  std::string reason;
  double homography_score_ratio = 0;
};

// The rotation cam2_from_cam1 the attitude measured, and how far a motion's may differ: the
// Tello reports whole degrees, and live the newest sample may be a telemetry period old while
// the drone turns.
struct RotationPrior {
  Eigen::Matrix3d cam2_from_cam1 = Eigen::Matrix3d::Identity();
  double tolerance_deg = 5;
};

// px1[i] and px2[i] are undistorted pixels of one match.
InitialisationOutcome ReconstructTwoViews(const Pinhole& camera,
                                          const std::vector<Eigen::Vector2d>& px1,
                                          const std::vector<Eigen::Vector2d>& px2,
                                          const InitialiserSettings& settings,
                                          const std::optional<RotationPrior>& rotation = {});

}  // namespace amaius::slam
