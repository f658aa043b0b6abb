// Metric scale and gravity for the monocular map from the drone's telemetry.
//
// The telemetry gives, per sample, the velocity in the gravity-aligned body-yaw frame, the
// attitude and the height above take-off. TelemetryTrack dead-reckons it into a z-up world
// frame T (x, y from the velocity turned by the yaw; z from the height, which does not drift)
// and gives the camera's position there: the body's plus the attitude times the lens's offset
// in the body (a drone that turns while it flies moves its lens and its centre differently).
// The alignment finds world_T_from_slam, a similarity:
//  - rotation from the attitude: each keyframe gives R_T_cam (attitude times the camera's
//    mount) against R_slam_cam; their chordal mean is the rotation (roll and pitch of the
//    attitude make the map's z the true vertical);
//  - scale from displacements between keyframes at least min_pair_s apart, with a constant
//    velocity bias b in the drone's heading frame estimated alongside (the drone measures its
//    velocity with its own sensors, so their bias turns with it; a world-frame bias would pass
//    for a scale error on a flight that keeps moving sideways while it turns):
//    dq_xy = s R dp_xy + H b, dq_z = s (R dp)_z, with H the heading integral over the pair,
//    solved by iteratively reweighted least squares (Huber), which also gives the scale's
//    standard deviation; the video's delay behind the telemetry, when searched, is the one
//    whose fit leaves the least Huber cost (the search's prior added);
//  - translation as the mean residual offset (horizontally from an anchor, when given).
// The paper's way (one ratio of displacement norms between the two initialisation frames) is
// EstimateFromTwoKeyframes.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/telemetry.h"
#include "core/umeyama.h"

namespace amaius::slam {

class TelemetryTrack {
 public:
  explicit TelemetryTrack(const Eigen::Vector3d& cam_in_body_m = Eigen::Vector3d::Zero())
      : cam_in_body_m_(cam_in_body_m) {}
  // Samples must come in time order; an older one is ignored.
  void Add(const TelemetrySample& sample);
  // Frames and samples are both stamped on arrival, and a frame arrives later than the telemetry
  // of the moment it shows (encoding, a longer path). Every lookup below takes a frame's stamp
  // and reads the telemetry this much before it.
  void SetVideoDelay(double delay_s) { video_delay_s_ = delay_s; }
  double video_delay_s() const { return video_delay_s_; }
  bool empty() const { return samples_.empty(); }
  double first_t_s() const { return samples_.empty() ? 0 : samples_.front().t_s; }
  double last_t_s() const { return samples_.empty() ? 0 : samples_.back().t_s; }
  // The camera's position in T at t_s (interpolated), less the drift of a velocity bias in the
  // heading frame; nullopt outside the samples' span.
  std::optional<Eigen::Vector3d> PositionAt(
      double t_s, const Eigen::Vector2d& bias_m_s = Eigen::Vector2d::Zero()) const;
  // The integral of the heading's rotation from the first sample to t_s: a constant velocity
  // bias b in the heading frame moves the dead reckoning by HeadingIntegralAt(t_s) * b.
  std::optional<Eigen::Matrix2d> HeadingIntegralAt(double t_s) const;
  // world_T_from_body at t_s.
  std::optional<Eigen::Matrix3d> RotationAt(double t_s) const;
  // The same, or the newest sample's when t_s is at most max_age_s past it (live, a frame
  // arrives before the telemetry that covers it).
  std::optional<Eigen::Matrix3d> RotationNear(double t_s, double max_age_s) const;
  // PositionAt, or carried on from the newest sample at its velocity up to max_age_s past it.
  std::optional<Eigen::Vector3d> PositionNear(
      double t_s, double max_age_s,
      const Eigen::Vector2d& bias_m_s = Eigen::Vector2d::Zero()) const;

 private:
  struct Sample {
    double t_s;
    Eigen::Vector3d body_T;      // the body's centre
    Eigen::Vector3d position_T;  // the camera's
    Eigen::Vector3d velocity_T;
    Eigen::Matrix2d heading_integral_s;  // of the heading's rotation since the first sample
    double roll, pitch, yaw;
  };
  struct Interpolated {
    Eigen::Vector3d position_T;
    Eigen::Matrix2d heading_integral_s;
  };
  // These take the telemetry's time.
  std::optional<Interpolated> InterpolatedAt(double t_s) const;
  std::optional<Eigen::Matrix3d> AttitudeAt(double t_s) const;
  Eigen::Vector3d cam_in_body_m_;
  double video_delay_s_ = 0;
  std::vector<Sample> samples_;
};

struct KeyframePose {
  double t_s = 0;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
};

struct AlignmentEstimate {
  Similarity3 world_T_from_slam;
  double scale_sigma = 0;          // standard deviation of the scale
  double rotation_spread_deg = 0;  // RMS of the per-keyframe rotations about their mean
  int keyframes = 0, pairs = 0, outlier_pairs = 0;
  double path_m = 0;                                            // telemetry travel over the window
  Eigen::Vector2d velocity_bias_m_s = Eigen::Vector2d::Zero();  // forward, left
  double video_delay_s = 0;  // the track's, or the better one the search found
};

// How far the dead reckoning's horizontal position wanders, per square root of a second (its
// velocity's noise and the wire's rounding, as measured on the simulator's Tello flights).
constexpr double kDeadReckoningWalkM = 0.02;

// Where an earlier map of the flight last put the camera centre (frame T): a new map continues
// from there by the telemetry's displacement since, rather than from the dead reckoning's
// absolute position, which has drifted over the whole flight.
struct AlignmentAnchor {
  double t_s = 0;
  Eigen::Vector3d centre_T = Eigen::Vector3d::Zero();
};

struct AlignmentSettings {
  double min_pair_s = 0.5;
  double min_path_m = 0.3;
  // Prior on the velocity bias (standard deviation per axis; 0: none). A drone that moves
  // sideways all along (a loop facing in or out) shows a sideways bias and a scale error alike;
  // the prior keeps the bias to what the sensor plausibly has.
  double bias_sigma_m_s = 0.01;
  std::optional<AlignmentAnchor> anchor;  // horizontal position only; the height is measured
  double anchor_sigma_m = 0.02;           // how well the earlier map placed its last keyframe
  // How far from the track's video delay to look for a better one (0: take it as it is). A
  // delay left out reads each keyframe's telemetry from another moment; on a flight that turns
  // and changes speed, 0.1 s of it shortens or stretches the map by about 1.5 %.
  double video_delay_search_s = 0;
  double video_delay_sigma_s = 0.1;  // prior about the track's delay, per window
};

// nullopt without enough keyframes inside the telemetry, motion or a sane solution.
std::optional<AlignmentEstimate> EstimateWindowAlignment(const std::vector<KeyframePose>& keyframes,
                                                         const TelemetryTrack& track,
                                                         const Eigen::Matrix3d& body_from_cam,
                                                         const AlignmentSettings& settings);

// The paper's estimate between two keyframes (with the rotation from the attitude).
std::optional<AlignmentEstimate> EstimateFromTwoKeyframes(const KeyframePose& first,
                                                          const KeyframePose& second,
                                                          const TelemetryTrack& track,
                                                          const Eigen::Matrix3d& body_from_cam);

}  // namespace amaius::slam
