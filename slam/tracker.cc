#include "slam/tracker.h"

#include <algorithm>
#include <limits>
#include <set>
#include <tuple>

#include "slam/bundle_adjustment.h"
#include "slam/matcher.h"
#include "slam/pose_fit.h"

namespace amaius::slam {
namespace {

constexpr double kMotionSearchRadiusPx = 15;  // ORB-SLAM's monocular window
constexpr double kInitWindowPx = 100;
// Frames kept to track once a map exists: 5 s at 30 fps each way, about 15 MB of features.
constexpr size_t kMaxWaitingFrames = 150;
constexpr double kMaxFrameGapS = 1.0;  // the constant-velocity model knows nothing across it
constexpr size_t kRematchKeyFrames = 8;  // the map the start's frames are matched against again

// The map points' found / visible counts (which cull them), put back as they were when it goes:
// tracking frames again, out of turn, leaves the map as it was.
class KeptCounts {
 public:
  explicit KeptCounts(const Map& map) {
    for (MapPoint* p : map.Points()) counts_.emplace_back(p, p->visible, p->found);
  }
  ~KeptCounts() {
    for (auto& [p, visible, found] : counts_) p->visible = visible, p->found = found;
  }
  KeptCounts(const KeptCounts&) = delete;
  KeptCounts& operator=(const KeptCounts&) = delete;

 private:
  std::vector<std::tuple<MapPoint*, int, int>> counts_;
};

MapPoint* Current(MapPoint* point) {
  while (point != nullptr && point->bad && point->replaced_by != nullptr)
    point = point->replaced_by;
  return point != nullptr && point->bad ? nullptr : point;
}

// A keyframe of a tracked frame, without the distorted pixels that only the frame's own
// result needs.
std::unique_ptr<KeyFrame> KeyFrameOf(const TrackingFrame& frame,
                                     const Eigen::Isometry3d& cam_from_world) {
  auto keyframe = std::make_unique<KeyFrame>();
  keyframe->frame_index = frame.index;
  keyframe->t_s = frame.t_s;
  keyframe->cam_from_world = cam_from_world;
  keyframe->features = frame.features;
  keyframe->features.distorted_px.clear();
  keyframe->features.distorted_px.shrink_to_fit();
  keyframe->points.assign(frame.features.size(), nullptr);
  return keyframe;
}

}  // namespace

Tracker::Tracker(const SlamSettings& settings, const Pinhole& camera, const OrbExtractor& orb,
                 LocalMapper& mapper)
    : settings_(settings), camera_(camera), orb_(orb), mapper_(mapper) {
  init_settings_.min_matches = settings.init_min_matches;
  init_settings_.min_triangulated = settings.init_min_points;
  init_settings_.min_parallax_deg = settings.init_min_parallax_deg;
}

void Tracker::Reset() {
  state_ = TrackingState::kNotInitialised;
  UnplaceStart();
  init_reference_.reset();
  placed_.clear();
  early_.clear();
  velocity_.reset();
  reference_ = last_keyframe_ = nullptr;
  local_keyframes_.clear();
  seen_generation_ = 0;
  last_ = TrackingFrame{};
  scale_watch_.Clear();
  unmapped_since_s_ = -1;
}

TrackingOutcome Tracker::Track(Map& map, TrackingFrame& frame) {
  frame.ResetMatches();
  if (state_ == TrackingState::kNotInitialised) return Initialise(map, frame);

  std::lock_guard lock(map.mutex);
  FollowMapTransforms(map);
  map.BeginTrackedFrame();
  for (auto& p : last_.points) p = Current(p);
  if (reference_ != nullptr && reference_->bad) reference_ = reference_->parent;
  // After a gap in the video the constant-velocity model knows nothing of the motion since.
  if (state_ == TrackingState::kOk && frame.t_s - last_.t_s > kMaxFrameGapS) {
    state_ = TrackingState::kLost;
    lost_since_s_ = frame.t_s;
    velocity_.reset();
  }
  TrackingOutcome outcome;
  bool ok = false;
  centre_prior_.reset();
  if (state_ == TrackingState::kOk) {
    centre_prior_ = CentrePriorAt(map, frame.t_s);
    ok = velocity_ && TrackWithMotionModel(frame);
    if (!ok) ok = TrackReferenceKeyFrame(frame);
  } else {
    ok = Relocalise(map, frame);
    outcome.relocalised = ok;
    if (ok) relocalised_t_s_ = frame.t_s;
  }
  if (ok) ok = TrackLocalMap(frame);
  if (ok && map.metric && position_source_) {
    scale_watch_.Add(frame.t_s, frame.cam_from_world.inverse().translation());
    // Both ends now: the telemetry's bias correction changes as its estimate does.
    const auto from = position_source_(scale_watch_.window_start_s()),
               to = position_source_(frame.t_s);
    if (from && to && scale_watch_.Contradicted(*to - *from)) {
      outcome.contradicted_since_s = scale_watch_.window_start_s();
      ok = false;
      UnplaceSince(*outcome.contradicted_since_s);  // not kept: a new map is due
    }
  }
  if (!ok) {
    scale_watch_.Clear();
    if (state_ == TrackingState::kOk) lost_since_s_ = frame.t_s;
    state_ = TrackingState::kLost;
    velocity_.reset();
    outcome.state = state_;
    frame.ResetMatches();
    Unplace(frame);
    return outcome;
  }
  state_ = TrackingState::kOk;
  unmapped_since_s_ = -1;
  velocity_ = frame.cam_from_world * last_.cam_from_world.inverse();
  outcome.inliers = DiscardOutliers(frame);
  if (NeedKeyFrame(map, frame)) {
    CreateKeyFrame(map, frame);
    outcome.keyframe = true;
  }
  if (!early_.empty() && map.Counters().keyframes >= kRematchKeyFrames)
    outcome.rematched = RematchEarlyFrames(map);
  outcome.state = state_;
  last_ = frame;
  // What a refutation may take back: a young map's frames (it may be discarded), a metric one's
  // since its scale window began.
  Place(frame, map.metric ? scale_watch_.window_start_s() : 0);
  return outcome;
}

void Tracker::ForgetMap() {
  UnplaceSince(-std::numeric_limits<double>::infinity());
  Reset();
}

void Tracker::Place(const TrackingFrame& frame, double refutable_from_s) {
  unplaced_.clear();
  placed_.push_back(frame);
  while (placed_.size() > kMaxWaitingFrames || placed_.front().t_s < refutable_from_s)
    placed_.pop_front();
}

void Tracker::Unplace(TrackingFrame frame) {
  unplaced_.push_back(std::move(frame));
  if (unplaced_.size() > kMaxWaitingFrames) unplaced_.pop_front();
}

void Tracker::UnplaceSince(double t_s) {
  const auto since = std::find_if(placed_.begin(), placed_.end(),
                                  [&](const TrackingFrame& f) { return f.t_s >= t_s; });
  unplaced_.insert(unplaced_.begin(), std::make_move_iterator(since),
                   std::make_move_iterator(placed_.end()));
  placed_.erase(since, placed_.end());
}

void Tracker::UnplaceStart() {
  if (init_reference_) Unplace(std::move(*init_reference_));
  for (TrackingFrame& frame : waiting_) Unplace(std::move(frame));
  waiting_.clear();
}

void Tracker::FollowMapTransforms(Map& map) {
  const auto& transforms = map.transforms();
  for (; seen_generation_ < map.generation(); ++seen_generation_) {
    const Similarity3& s = transforms[static_cast<size_t>(seen_generation_)];
    last_.cam_from_world = TransformCamFromWorld(last_.cam_from_world, s);
    scale_watch_.Transform(s);
    if (velocity_) velocity_->translation() *= s.scale;
  }
}

TrackingOutcome Tracker::Initialise(Map& map, TrackingFrame& frame) {
  TrackingOutcome outcome;
  if (!init_reference_ || static_cast<int>(frame.features.size()) <= init_settings_.min_matches) {
    if (static_cast<int>(frame.features.size()) > init_settings_.min_matches)
      RestartInitialisation(frame);
    return outcome;
  }
  const MatchContext context{camera_, orb_};
  std::vector<int> matches;
  const int matched = SearchForInitialisation(context, init_reference_->features, frame.features,
                                              init_predicted_px_, matches, kInitWindowPx);
  if (matched < init_settings_.min_matches) {
    last_init_failure_ = "too few matches (" + std::to_string(matched) + ")";
    RestartInitialisation(frame);
    return outcome;
  }
  std::vector<Eigen::Vector2d> px1, px2;
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] < 0) continue;
    px1.push_back(init_reference_->features.points_px[i]);
    px2.push_back(frame.features.points_px[static_cast<size_t>(matches[i])]);
    pairs.emplace_back(static_cast<int>(i), matches[i]);
  }
  std::optional<RotationPrior> rotation;
  if (const auto attitude = AttitudesAt(init_reference_->t_s, frame.t_s))
    rotation = RotationPrior{attitude->to.transpose() * attitude->from};
  const InitialisationOutcome attempt =
      ReconstructTwoViews(camera_, px1, px2, init_settings_, rotation);
  if (!attempt.reconstruction) {
    last_init_failure_ = attempt.reason;
    if (waiting_.size() < kMaxWaitingFrames) waiting_.push_back(frame);
    return outcome;
  }
  std::lock_guard lock(map.mutex);
  KeyFrame* first = map.AddKeyFrame(KeyFrameOf(*init_reference_, Eigen::Isometry3d::Identity()));
  KeyFrame* second = map.AddKeyFrame(KeyFrameOf(frame, attempt.reconstruction->cam2_from_cam1));
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& point = attempt.reconstruction->points_cam1[k];
    if (!point) continue;
    MapPoint* created = map.AddPoint(*point, second);
    created->first_keyframe_id = second->id;
    map.AddObservation(created, first, pairs[k].first);
    map.AddObservation(created, second, pairs[k].second);
    map.UpdatePointAppearance(created, orb_);
  }
  map.UpdateConnections(first);
  map.UpdateConnections(second);
  GlobalBundleAdjustment(map, camera_, orb_, 20);
  const double median_depth = first->MedianDepth();
  if (median_depth <= 0 || second->TrackedPoints(1) < init_settings_.min_triangulated) {
    last_init_failure_ = "too few points after bundle adjustment";
    RestartInitialisation(frame);
    outcome.discard_map = true;
    return outcome;
  }
  // Median scene depth 1: the unit of the map until telemetry makes it metric.
  Similarity3 normalise;
  normalise.scale = 1 / median_depth;
  map.Transform(normalise);
  seen_generation_ = map.generation();
  outcome.tracked_before = TrackWaitingFrames(map, *first);

  frame.cam_from_world = second->cam_from_world;
  frame.ResetMatches();
  for (size_t i = 0; i < second->points.size(); ++i) frame.points[i] = second->points[i];
  last_ = frame;
  for (const TrackingFrame& placed : outcome.tracked_before) Place(placed, 0);
  Place(frame, 0);
  early_ = outcome.tracked_before;
  early_generation_ = seen_generation_;
  reference_ = last_keyframe_ = second;
  last_keyframe_t_s_ = frame.t_s;
  local_keyframes_ = {first, second};
  state_ = TrackingState::kOk;
  mapper_.Enqueue({first, second});
  outcome.state = state_;
  outcome.initialised_now = true;
  outcome.keyframe = true;
  outcome.inliers = second->TrackedPoints(1);
  return outcome;
}

std::vector<TrackingFrame> Tracker::RematchEarlyFrames(Map& map) {
  const KeptCounts counts(map);
  // The map is still small: all its points are the local map. (The frames' own matches may
  // have been freed since.)
  std::vector<MapPoint*> candidates;
  for (MapPoint* p : map.Points())
    if (!p->bad) candidates.push_back(p);
  const MatchContext context{camera_, orb_};
  std::vector<TrackingFrame> rematched;
  for (TrackingFrame& frame : early_) {
    for (uint64_t g = early_generation_; g < map.generation(); ++g) {
      frame.cam_from_world =
          TransformCamFromWorld(frame.cam_from_world, map.transforms()[static_cast<size_t>(g)]);
    }
    const int matched = frame.Matched();
    frame.ResetMatches();
    SearchByProjection(context, frame, candidates, 1.0);
    OptimizePose(camera_, orb_, frame);
    if (DiscardOutliers(frame) > matched) rematched.push_back(std::move(frame));
  }
  early_.clear();
  return rematched;
}

void Tracker::RestartInitialisation(const TrackingFrame& reference) {
  UnplaceStart();
  init_reference_ = reference;
  init_predicted_px_ = reference.features.points_px;
}

std::vector<TrackingFrame> Tracker::TrackWaitingFrames(const Map& map, const KeyFrame& first) {
  const KeptCounts counts(map);
  std::vector<TrackingFrame*> frames;
  for (TrackingFrame& frame : waiting_) frames.push_back(&frame);
  std::vector<TrackingFrame> forward = TrackInTurn(first, frames);
  frames.clear();
  for (auto it = unplaced_.rbegin(); it != unplaced_.rend(); ++it) frames.push_back(&*it);
  std::vector<TrackingFrame> tracked = TrackInTurn(first, frames);
  std::reverse(tracked.begin(), tracked.end());
  TrackingFrame& own = tracked.emplace_back(*init_reference_);  // the first keyframe's frame
  own.points = first.points;
  own.outlier.assign(own.points.size(), 0);
  own.cam_from_world = first.cam_from_world;
  std::move(forward.begin(), forward.end(), std::back_inserter(tracked));
  init_reference_.reset();
  waiting_.clear();
  unplaced_.clear();
  velocity_.reset();
  return tracked;
}

std::vector<TrackingFrame> Tracker::TrackInTurn(const KeyFrame& first,
                                                const std::vector<TrackingFrame*>& frames) {
  last_ = *init_reference_;
  last_.points = first.points;
  last_.outlier.assign(last_.points.size(), 0);
  last_.cam_from_world = first.cam_from_world;
  velocity_ = Eigen::Isometry3d::Identity();  // it hovered or crept: too little parallax
  centre_prior_.reset();
  std::vector<TrackingFrame> tracked;
  for (TrackingFrame* frame : frames) {
    if (std::abs(frame->t_s - last_.t_s) > kMaxFrameGapS) break;
    frame->ResetMatches();
    if (!TrackWithMotionModel(*frame) || !TrackLocalMap(*frame)) break;
    DiscardOutliers(*frame);
    velocity_ = frame->cam_from_world * last_.cam_from_world.inverse();
    last_ = *frame;
    tracked.push_back(std::move(*frame));
  }
  return tracked;
}

bool Tracker::TrackWithMotionModel(TrackingFrame& frame) {
  const MatchContext context{camera_, orb_};
  frame.cam_from_world = *velocity_ * last_.cam_from_world;
  frame.ResetMatches();
  int matches = SearchByProjection(context, frame, last_, kMotionSearchRadiusPx);
  if (matches < 20) {
    frame.ResetMatches();
    matches = SearchByProjection(context, frame, last_, 2 * kMotionSearchRadiusPx);
  }
  if (matches < 20) return false;
  OptimizePose(camera_, orb_, frame, centre_prior_);
  return DiscardOutliers(frame) >= 10;
}

bool Tracker::TrackReferenceKeyFrame(TrackingFrame& frame) {
  if (reference_ == nullptr || reference_->bad) return false;
  frame.ResetMatches();
  if (SearchByDescriptors(*reference_, frame, 0.7) < 15) return false;
  frame.cam_from_world = last_.cam_from_world;
  OptimizePose(camera_, orb_, frame);
  return DiscardOutliers(frame) >= 10;
}

bool Tracker::TrackLocalMap(TrackingFrame& frame) {
  // Local keyframes: those that see the frame's points, and their best neighbours.
  const uint64_t search = ++local_searches_;
  std::vector<KeyFrame*> sharing;
  for (MapPoint* p : frame.points) {
    if (p == nullptr || p->bad) continue;
    for (auto& [kf, index] : p->observations) {
      if (kf->local_search != search) {
        kf->local_search = search;
        kf->shared_with_frame = 0;
        sharing.push_back(kf);
      }
      ++kf->shared_with_frame;
    }
  }
  if (sharing.empty()) return false;
  std::vector<std::pair<int, KeyFrame*>> ranked;
  for (KeyFrame* kf : sharing)
    if (!kf->bad) ranked.emplace_back(kf->shared_with_frame, kf);
  std::sort(ranked.begin(), ranked.end(), [](auto& a, auto& b) {
    return a.first != b.first ? a.first > b.first : a.second->id < b.second->id;
  });
  std::set<KeyFrame*, ById> local;
  local_keyframes_.clear();
  for (auto& [count, kf] : ranked) {
    if (local.size() >= 80) break;
    if (local.insert(kf).second) local_keyframes_.push_back(kf);
  }
  if (!ranked.empty()) reference_ = ranked.front().second;
  const std::vector<KeyFrame*> first_ring = local_keyframes_;
  for (KeyFrame* kf : first_ring) {
    if (local.size() >= 80) break;
    for (KeyFrame* neighbour : kf->BestCovisible(10)) {
      if (neighbour->bad || !local.insert(neighbour).second) continue;
      local_keyframes_.push_back(neighbour);
      break;
    }
    if (kf->parent != nullptr && !kf->parent->bad && local.insert(kf->parent).second)
      local_keyframes_.push_back(kf->parent);
  }
  // The local keyframes' points not matched yet, each once.
  for (MapPoint* p : frame.points)
    if (p != nullptr) {
      p->local_search = search;
      ++p->visible;
    }
  std::vector<MapPoint*> candidates;
  for (KeyFrame* kf : local_keyframes_)
    for (MapPoint* p : kf->points)
      if (p != nullptr && !p->bad && p->local_search != search) {
        p->local_search = search;
        candidates.push_back(p);
      }
  const bool just_relocalised =
      frame.t_s - relocalised_t_s_ < 2 * settings_.keyframe_max_interval_s;
  const MatchContext context{camera_, orb_};
  SearchByProjection(context, frame, candidates, just_relocalised ? 3.0 : 1.0);
  OptimizePose(camera_, orb_, frame, centre_prior_);
  int inliers = 0;
  for (size_t i = 0; i < frame.points.size(); ++i) {
    MapPoint* p = frame.points[i];
    if (p == nullptr || frame.outlier[i]) continue;
    ++p->found;
    if (!p->observations.empty()) ++inliers;
  }
  const int needed = just_relocalised && !relocalised_at_prediction_
                         ? std::max(50, settings_.min_tracked_points)
                         : settings_.min_tracked_points;
  return inliers >= needed;
}

std::optional<Tracker::Attitudes> Tracker::AttitudesAt(double from_t_s, double to_t_s) const {
  if (!rotation_source_) return std::nullopt;
  const auto from = rotation_source_(from_t_s), to = rotation_source_(to_t_s);
  if (!from || !to) return std::nullopt;
  return Attitudes{*from, *to};
}

std::optional<Eigen::Matrix3d> Tracker::PredictedRotation(double t_s) const {
  const auto attitude = AttitudesAt(last_.t_s, t_s);
  if (!attitude) return std::nullopt;
  // R_world_cam(now) = R_world_cam(then) * R_cam(then)_cam(now), the latter from the attitude.
  return Eigen::Matrix3d(last_.cam_from_world.linear().transpose() * attitude->from.transpose() *
                         attitude->to);
}

std::optional<CentrePrior> Tracker::CentrePriorAt(const Map& map, double t_s) const {
  // Telemetry velocity noise and its 0.1 m/s rounding integrate to about 5 cm/s.
  constexpr double kSigmaPerS = 0.05;
  if (settings_.telemetry_prior_sigma_m <= 0) return std::nullopt;
  const auto predicted = PredictedPose(map, t_s);
  if (!predicted) return std::nullopt;
  CentrePrior prior{predicted->inverse().translation(),
                    Eigen::Vector3d::Constant(settings_.telemetry_prior_sigma_m +
                                              kSigmaPerS * (t_s - last_.t_s))};
  // The height is measured, not integrated: it holds the centre's z absolutely.
  if (settings_.telemetry_height_sigma_m > 0) {
    prior.centre_world.z() = position_source_(t_s)->z();
    prior.sigma_m.z() = settings_.telemetry_height_sigma_m;
  }
  return prior;
}

std::optional<Eigen::Isometry3d> Tracker::PredictedPose(const Map& map, double t_s) const {
  if (!map.metric || !position_source_) return std::nullopt;
  const auto rotation = PredictedRotation(t_s);
  const auto then = position_source_(last_.t_s), now = position_source_(t_s);
  if (!rotation || !then || !now) return std::nullopt;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear() = *rotation;
  world_from_cam.translation() = last_.cam_from_world.inverse().translation() + (*now - *then);
  return world_from_cam.inverse();
}

bool Tracker::RelocaliseAtPrediction(Map& map, TrackingFrame& frame,
                                     const Eigen::Isometry3d& predicted_cam_from_world) {
  // Dead reckoning over a few seconds is off by a decimetre and a degree or two: 50 px and
  // more at 2 m. The wide search's many wrong matches go to PnP RANSAC.
  constexpr double kWideSearchFactor = 20;
  constexpr size_t kNearestKeyFrames = 20;
  const Eigen::Vector3d centre = predicted_cam_from_world.inverse().translation();
  const Eigen::Vector3d axis = predicted_cam_from_world.linear().row(2).transpose();
  std::vector<std::pair<double, KeyFrame*>> near;
  for (KeyFrame* kf : map.KeyFrames())
    if (kf->cam_from_world.linear().row(2).dot(axis) > 0.5)  // looking within 60 degrees
      near.emplace_back((kf->CentreWorld() - centre).norm(), kf);
  if (near.empty()) return false;
  std::stable_sort(near.begin(), near.end(), [](auto& a, auto& b) { return a.first < b.first; });
  near.resize(std::min(near.size(), kNearestKeyFrames));
  std::vector<KeyFrame*> nearest;
  for (auto& [distance, kf] : near) nearest.push_back(kf);
  const std::vector<MapPoint*> points = PointsSeenBy(nearest);
  const MatchContext context{camera_, orb_};
  frame.cam_from_world = predicted_cam_from_world;
  frame.ResetMatches();
  if (SearchByProjection(context, frame, points, kWideSearchFactor) < 15) {
    if (unmapped_since_s_ < 0) unmapped_since_s_ = frame.t_s;
    unmapped_last_s_ = frame.t_s;
    return false;
  }
  unmapped_since_s_ = -1;
  if (!FitPoseToMatches(camera_, orb_, frame)) return false;
  SearchByProjection(context, frame, points, 3.0);
  // The telemetry vouches for the pose: the usual tracking threshold is enough.
  constexpr double kMaxPredictionErrorM = 0.5;
  if (OptimizePose(camera_, orb_, frame) < settings_.min_tracked_points ||
      (frame.cam_from_world.inverse().translation() - centre).norm() > kMaxPredictionErrorM)
    return false;
  reference_ = near.front().second;
  return true;
}

bool Tracker::Relocalise(Map& map, TrackingFrame& frame) {
  // Repeated textures can fit a wrong pose; the attitude says which way the camera looks.
  constexpr double kMaxRotationDisagreementDeg = 20;
  const std::optional<Eigen::Matrix3d> predicted_world_from_cam = PredictedRotation(frame.t_s);
  auto agrees = [&] {
    if (!predicted_world_from_cam) return true;
    const Eigen::Matrix3d difference = frame.cam_from_world.linear() * *predicted_world_from_cam;
    if (Eigen::AngleAxisd(difference).angle() * 180 / M_PI <= kMaxRotationDisagreementDeg)
      return true;
    ++relocalisations_refused_;
    return false;
  };
  // A metric map and the telemetry say where the camera is: search there first.
  const auto predicted = PredictedPose(map, frame.t_s);
  relocalised_at_prediction_ =
      predicted && RelocaliseAtPrediction(map, frame, *predicted) && agrees();
  if (relocalised_at_prediction_) return true;
  // Live, the first frames after a link gap come before the telemetry that covers them: wait
  // for it a while rather than trust a pose the repeated textures may fit anywhere.
  constexpr double kTelemetryWaitS = 1.0;
  if (!predicted && map.metric && position_source_ && position_source_(last_.t_s) &&
      !position_source_(frame.t_s) && frame.t_s - lost_since_s_ < kTelemetryWaitS)
    return false;
  // Where there is a prediction, a pose found otherwise must still lie near it (dead reckoning
  // drifts with the distance flown).
  auto near_prediction = [&] {
    if (!predicted) return true;
    const Eigen::Vector3d predicted_centre = predicted->inverse().translation();
    const double travelled_m =
        (predicted_centre - last_.cam_from_world.inverse().translation()).norm();
    const double limit_m = 1.0 + 0.2 * travelled_m;
    if ((frame.cam_from_world.inverse().translation() - predicted_centre).norm() <= limit_m)
      return true;
    ++relocalisations_refused_;
    return false;
  };
  // Candidates: the keyframes around where tracking was lost, newest first, then the rest.
  std::vector<KeyFrame*> candidates;
  std::set<KeyFrame*, ById> added;
  auto add = [&](KeyFrame* kf) {
    if (kf != nullptr && !kf->bad && added.insert(kf).second) candidates.push_back(kf);
  };
  add(reference_);
  if (reference_ != nullptr)
    for (KeyFrame* kf : reference_->BestCovisible(4)) add(kf);
  // Then the rest, a few per frame in turn, so a lost frame costs a bounded time.
  constexpr size_t kCandidatesPerFrame = 8;
  std::vector<KeyFrame*> all = map.KeyFrames();
  for (size_t k = 0; k < all.size() && candidates.size() < kCandidatesPerFrame; ++k)
    add(all[(relocalisation_cursor_ + k) % all.size()]);
  relocalisation_cursor_ += kCandidatesPerFrame;
  const MatchContext context{camera_, orb_};
  for (KeyFrame* kf : candidates) {
    frame.ResetMatches();
    if (SearchByDescriptors(*kf, frame, 0.75) < 15 || !FitPoseToMatches(camera_, orb_, frame))
      continue;
    // More points by projection from the candidate, then once more.
    std::vector<MapPoint*> more;
    for (MapPoint* p : kf->points)
      if (p != nullptr && !p->bad) more.push_back(p);
    SearchByProjection(context, frame, more, 3.0);
    if (OptimizePose(camera_, orb_, frame) >= 50 && agrees() && near_prediction()) {
      reference_ = kf;
      return true;
    }
  }
  frame.ResetMatches();
  return false;
}

bool Tracker::NeedKeyFrame(Map& map, const TrackingFrame& frame) const {
  if (reference_ == nullptr) return false;
  // Within a frame's time of the minimum interval counts as reached (stamps jitter).
  if (frame.t_s - last_keyframe_t_s_ < settings_.keyframe_min_interval_s - 0.01) return false;
  const size_t keyframes = map.Counters().keyframes;
  const bool just_relocalised = frame.t_s - relocalised_t_s_ < settings_.keyframe_max_interval_s;
  if (just_relocalised && !relocalised_at_prediction_ && keyframes > 30) return false;
  const int reference_points = reference_->TrackedPoints(keyframes <= 2 ? 2 : 3);
  int tracked = 0;
  for (size_t i = 0; i < frame.points.size(); ++i)
    if (frame.points[i] != nullptr && !frame.outlier[i] && !frame.points[i]->observations.empty())
      ++tracked;
  // A camera that has neither moved nor turned since the last keyframe gives it nothing to
  // triangulate: hovering must not fill the map with copies (and cull its points by them).
  if (last_keyframe_ != nullptr && !last_keyframe_->bad &&
      tracked > 2 * settings_.min_tracked_points) {
    const Eigen::Isometry3d kf_from_frame =
        last_keyframe_->cam_from_world * frame.cam_from_world.inverse();
    const double baseline = kf_from_frame.translation().norm();
    const double turned_deg = Eigen::AngleAxisd(kf_from_frame.linear()).angle() * 180 / M_PI;
    if (baseline < 0.02 * last_keyframe_->MedianDepth() && turned_deg < 5) return false;
  }
  const bool idle = mapper_.Idle();
  const bool long_gap = frame.t_s - last_keyframe_t_s_ >= settings_.keyframe_max_interval_s;
  const bool weak = tracked < settings_.keyframe_tracked_ratio * reference_points && tracked > 15;
  if (!((long_gap || idle) && weak)) return false;
  if (idle || settings_.wait_for_mapping) return true;
  mapper_.InterruptBundleAdjustment();
  return false;
}

KeyFrame* Tracker::CreateKeyFrame(Map& map, const TrackingFrame& frame) {
  KeyFrame* kf = map.AddKeyFrame(KeyFrameOf(frame, frame.cam_from_world));
  for (size_t i = 0; i < frame.points.size(); ++i)
    if (MapPoint* p = frame.points[i]; p != nullptr && !p->bad && !frame.outlier[i])
      map.AddObservation(p, kf, static_cast<int>(i));
  map.UpdateConnections(kf);
  reference_ = last_keyframe_ = kf;
  last_keyframe_t_s_ = frame.t_s;
  mapper_.Enqueue({kf});
  return kf;
}

}  // namespace amaius::slam
