// Tracking (ORB-SLAM §V): pose of each frame from the constant-velocity model or the
// reference keyframe, refined against the local map; the keyframe decision; monocular
// initialisation; relocalisation after loss.
#pragma once

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/settings.h"
#include "slam/initializer.h"
#include "slam/local_mapper.h"
#include "slam/map.h"
#include "slam/scale_watch.h"
#include "slam/tracking_frame.h"

namespace amaius::slam {

enum class TrackingState { kNotInitialised, kOk, kLost };

struct TrackingOutcome {
  TrackingState state = TrackingState::kNotInitialised;
  bool initialised_now = false;
  bool relocalised = false;
  bool keyframe = false;
  bool discard_map = false;  // initialisation failed after building a map: start a fresh one
  // The telemetry contradicts the map's scale since that time: its frames since are not to be
  // trusted, and a new map is due.
  std::optional<double> contradicted_since_s;
  int inliers = 0;
  // At initialisation: the frames before it that no map holds, tracked now from the first
  // keyframe on, forward (the first view's frame and those after it, which waited for
  // parallax) and back (those before the first view: a failed start's, lost ones, a refuted
  // map's), each way up to one that fails; oldest first.
  std::vector<TrackingFrame> tracked_before;
  // Those frames again once the map has grown past its first views, matched against it (where
  // that matched more of its points).
  std::vector<TrackingFrame> rematched;
};

class Tracker {
 public:
  Tracker(const SlamSettings& settings, const Pinhole& camera, const OrbExtractor& orb,
          LocalMapper& mapper);

  // world_T_from_cam at a time from the drone's attitude, when known: relocalisation must
  // agree with it.
  using RotationSource = std::function<std::optional<Eigen::Matrix3d>(double t_s)>;
  void SetRotationSource(RotationSource source) { rotation_source_ = std::move(source); }
  // The body's position in the telemetry's frame T at a time, dead-reckoned: after a loss in
  // a metric map (which shares T) it predicts where the camera has gone.
  using PositionSource = std::function<std::optional<Eigen::Vector3d>(double t_s)>;
  void SetPositionSource(PositionSource source) { position_source_ = std::move(source); }

  // Tracks one frame against `map`; frame.cam_from_world and frame.points hold the result.
  TrackingOutcome Track(Map& map, TrackingFrame& frame);
  void Reset();  // back to initialisation (a new map; the frames the old one holds stay its own)
  // Back to initialisation, the map's frames given back: its path was refuted and it is gone.
  void ForgetMap();

  TrackingState state() const { return state_; }
  KeyFrame* last_keyframe() const { return last_keyframe_; }  // the newest this map made
  double lost_since_s() const { return lost_since_s_; }
  const std::string& last_init_failure() const { return last_init_failure_; }
  int relocalisations_refused() const { return relocalisations_refused_; }
  // How long the telemetry's predicted views have held none of this map's points, frame after
  // frame while lost: the camera looks where this map has never been.
  double unmapped_for_s() const {
    return unmapped_since_s_ < 0 ? 0 : unmapped_last_s_ - unmapped_since_s_;
  }
  // The map generation the last frame's pose is expressed in.
  uint64_t seen_generation() const { return seen_generation_; }

 private:
  void FollowMapTransforms(Map& map);
  TrackingOutcome Initialise(Map& map, TrackingFrame& frame);
  void RestartInitialisation(const TrackingFrame& reference);
  // The waiting frames and those before the first view, from the first keyframe on with the
  // constant-velocity model; the map's points are left as they were (their found / visible
  // counts, which cull them).
  std::vector<TrackingFrame> TrackWaitingFrames(const Map& map, const KeyFrame& first);
  // Frames one after another from the first view's, up to one that fails: those tracked.
  std::vector<TrackingFrame> TrackInTurn(const KeyFrame& first,
                                         const std::vector<TrackingFrame*>& frames);
  // The frames the current map holds (those a refutation cannot take back let go), or that none
  // does: the start's, a refuted map's since a time.
  void Place(const TrackingFrame& frame, double refutable_from_s);
  void Unplace(TrackingFrame frame);
  void UnplaceSince(double t_s);
  void UnplaceStart();
  // The frames placed at the start, matched against the local map again (their poses refined).
  std::vector<TrackingFrame> RematchEarlyFrames(Map& map);
  bool TrackWithMotionModel(TrackingFrame& frame);
  bool TrackReferenceKeyFrame(TrackingFrame& frame);
  bool TrackLocalMap(TrackingFrame& frame);
  bool Relocalise(Map& map, TrackingFrame& frame);
  // Matches the map points of the keyframes around a predicted pose by projection.
  bool RelocaliseAtPrediction(Map& map, TrackingFrame& frame,
                              const Eigen::Isometry3d& predicted_cam_from_world);
  // The attitude's world_from_cam rotations at two times, where the telemetry has both.
  struct Attitudes {
    Eigen::Matrix3d from, to;
  };
  std::optional<Attitudes> AttitudesAt(double from_t_s, double to_t_s) const;
  // The rotation world_from_cam the attitude predicts for the frame since the last tracked one.
  std::optional<Eigen::Matrix3d> PredictedRotation(double t_s) const;
  // cam_from_world from the attitude and the dead-reckoned displacement (metric maps only).
  // Where the telemetry puts this frame's camera centre, for pose optimisation.
  std::optional<CentrePrior> CentrePriorAt(const Map& map, double t_s) const;
  std::optional<Eigen::Isometry3d> PredictedPose(const Map& map, double t_s) const;
  bool NeedKeyFrame(Map& map, const TrackingFrame& frame) const;
  KeyFrame* CreateKeyFrame(Map& map, const TrackingFrame& frame);

  SlamSettings settings_;
  Pinhole camera_;
  const OrbExtractor& orb_;
  LocalMapper& mapper_;
  InitialiserSettings init_settings_;

  TrackingState state_ = TrackingState::kNotInitialised;
  std::optional<TrackingFrame> init_reference_;
  std::vector<Eigen::Vector2d> init_predicted_px_;
  std::vector<TrackingFrame> waiting_;  // since init_reference_, not initialised
  // Before init_reference_ (or the frame now tracked): frames no kept map holds, oldest first,
  // none placed since; and the current map's newest frames, unplaced if it is refuted.
  std::deque<TrackingFrame> unplaced_, placed_;
  // The frames placed at the start, in the map generation early_generation_: the map they were
  // matched against held the first two views' points only.
  std::vector<TrackingFrame> early_;
  uint64_t early_generation_ = 0;
  std::string last_init_failure_;
  TrackingFrame last_;
  std::optional<Eigen::Isometry3d> velocity_;  // cam_now_from_cam_last
  KeyFrame* reference_ = nullptr;
  KeyFrame* last_keyframe_ = nullptr;
  double last_keyframe_t_s_ = 0;
  double relocalised_t_s_ = -1e9;
  double lost_since_s_ = 0;
  uint64_t seen_generation_ = 0;
  std::vector<KeyFrame*> local_keyframes_;
  uint64_t local_searches_ = 0;  // marks the points and keyframes a search has listed
  RotationSource rotation_source_;
  PositionSource position_source_;
  int relocalisations_refused_ = 0;
  std::optional<CentrePrior> centre_prior_;  // this frame's, from the telemetry
  ScaleWatch scale_watch_;
  bool relocalised_at_prediction_ = false;  // the last relocalisation: at the telemetry's pose
  double unmapped_since_s_ = -1, unmapped_last_s_ = -1;  // -1: the predicted view was mapped
  size_t relocalisation_cursor_ = 0;
};

}  // namespace amaius::slam
