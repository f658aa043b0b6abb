#include "slam/slam.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "core/logging.h"
#include "slam/loop_closer.h"
#include "slam/scale_graph.h"

namespace amaius::slam {
namespace {

OrbSettings ToOrb(const SlamSettings& s) {
  constexpr int kCellPx = 30;
  return {s.features,
          s.pyramid_levels,
          s.pyramid_scale,
          {kCellPx, s.fast_threshold, s.fast_min_threshold}};
}

// Corrections smaller than these are not worth moving the map for.
constexpr double kMinScaleChange = 0.002;
constexpr double kMinRotationChangeDeg = 0.1;
constexpr double kMaxRelativeScaleSigma = 0.05;
constexpr double kMaxScaleJump = 0.1;
constexpr double kMaxRotationJumpDeg = 5;
// A map not yet metric whose path fits the telemetry's this loosely, over this many keyframes,
// is misshapen (a healthy young map's estimate is within 12 %, on the bench's flights).
constexpr double kMisshapenRelativeScaleSigma = 0.2;
constexpr int kMisshapenMinKeyframes = 4;

}  // namespace

Slam::Slam(const SlamSettings& settings, const CameraProfile& camera)
    : settings_(settings),
      camera_profile_(camera),
      orb_(ToOrb(settings), camera),
      camera_(
          Pinhole::FromProfile(camera, orb_.undistorter().min_px(), orb_.undistorter().max_px())),
      mapper_(
          settings, camera_, orb_, [this](Map& map, KeyFrame*) { AlignWithTelemetry(map); },
          TelemetryTerms{settings.telemetry_in_bundle_adjustment ? Telemetry().displacements
                                                                 : DisplacementSource{},
                         Telemetry().heights, Telemetry().headings}),
      tracker_(settings, camera_, orb_, mapper_),
      telemetry_(camera.body_from_cam.translation()) {
  telemetry_.SetVideoDelay(settings.video_delay_s);
  summary_.video_delay_s = settings.video_delay_s;
  maps_.push_back(std::make_unique<Map>());
  mapper_.SetMap(maps_.back().get());
  tracker_.SetRotationSource([this](double t_s) -> std::optional<Eigen::Matrix3d> {
    std::lock_guard lock(telemetry_mutex_);
    const auto world_from_body = telemetry_.RotationNear(t_s, 0.5);
    if (!world_from_body) return std::nullopt;
    return Eigen::Matrix3d(*world_from_body * camera_profile_.body_from_cam.linear());
  });
  tracker_.SetPositionSource([this](double t_s) -> std::optional<Eigen::Vector3d> {
    std::lock_guard lock(telemetry_mutex_);
    // Only differences are used: the bias's drift is taken off from the first sample on.
    return telemetry_.PositionNear(t_s, 0.5, velocity_bias_m_s_);
  });
  mapping_thread_ = std::thread([this] { mapper_.Run(); });
}

Slam::~Slam() {
  mapper_.Stop();
  mapping_thread_.join();
}

void Slam::AddTelemetry(const TelemetrySample& sample) {
  std::lock_guard lock(telemetry_mutex_);
  telemetry_.Add(sample);
}

void Slam::Finish() {
  mapper_.WaitIdle();
  JoinMapsAcrossShortLosses();
  const TelemetryTerms telemetry = Telemetry();
  for (size_t index = 0; index < maps_.size(); ++index) {
    Map& map = *maps_[index];
    const auto start = std::chrono::steady_clock::now();
    LoopClosureReport report;
    BaReport adjustment;
    ScaleGraphReport scale;
    {
      std::lock_guard lock(map.mutex);
      if (map.metric && settings_.scale_drift_correction) {
        ScaleGraphSettings graph;
        graph.bias_sigma_m_s = settings_.telemetry_bias_sigma_m_s;
        scale = CorrectScaleDrift(map, telemetry, graph);
        // The bias the live alignment held had taken up part of the drift.
        if (scale.applied) {
          std::lock_guard telemetry_lock(telemetry_mutex_);
          velocity_bias_m_s_ = scale.bias_m_s;
        }
      }
      if (settings_.loop_closure)
        report = CloseLoops(map, camera_, orb_, map.metric ? telemetry : TelemetryTerms{}, {});
      // Without a loop's adjustment, a metric map still gets one with the telemetry.
      if (report.loops == 0 && map.metric && settings_.final_adjustment_iterations > 0)
        adjustment = GlobalBundleAdjustment(map, camera_, orb_,
                                            settings_.final_adjustment_iterations, telemetry);
    }
    // The corrected map, aligned with the telemetry once more.
    if (report.loops > 0 || adjustment.applied || scale.applied) AlignWithTelemetry(map);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const BaReport& whole = report.loops > 0 ? report.bundle_adjustment : adjustment;
    // A corrected map is worth a warning: its shape changed at the end of the flight.
    if (scale.keyframes > 0)
      ModuleLogger("slam")->log(
          scale.applied ? spdlog::level::warn : spdlog::level::info,
          "map {}: keyframe scales against the telemetry x{:.3f} to x{:.3f} over {} keyframes, "
          "{}; {:.0f} ms",
          index, scale.min_scale, scale.max_scale, scale.keyframes,
          scale.applied ? "scale drift corrected" : "left as they were", scale.ms);
    ModuleLogger("slam")->info(
        "map {}: {} loops closed, {} points fused, keyframes moved up to {:.3f} m; {} keyframes "
        "adjusted with {} telemetry displacements; {:.0f} ms",
        index, report.loops, report.points_fused, report.max_correction_m, whole.keyframes,
        whole.displacements, ms);
    std::lock_guard summary_lock(summary_mutex_);
    summary_.loops_closed += report.loops;
    summary_.loop_points_fused += report.points_fused;
    summary_.finish_ms += ms;
  }
}

void Slam::JoinMapsAcrossShortLosses() {
  // Metric maps share the telemetry's frame, a later one placed from where the one before
  // left off. Each map's own alignment with the telemetry tells a forward velocity bias from
  // the scale poorly on a straight leg; joined, two maps are adjusted and aligned as one, tied
  // by the telemetry's displacement across the gap between them. That tie is off by the dead
  // reckoning's walk (1 cm over a second in the adjustment) plus the bias's error (about
  // 1 cm/s, slam.telemetry_bias_sigma_m_s) times the gap: a few centimetres over 2 s, but over
  // longer gaps it bends the joint map (the bench's corridor, seed 1, joined across 5 s:
  // 3.5 -> 6.1 cm SE(3) ATE), hence slam.join_maps_within_s.
  const auto time_span = [](const Map& map) -> std::optional<std::pair<double, double>> {
    const std::vector<KeyFrame*> keyframes = map.KeyFrames();
    if (keyframes.empty()) return std::nullopt;
    return std::pair{keyframes.front()->t_s, keyframes.back()->t_s};
  };
  for (size_t later_index = maps_.size() - 1; later_index >= 1; --later_index) {
    const std::optional<size_t> earlier_index = LatestMetricMapBefore(later_index);
    if (!earlier_index) continue;
    Map& earlier = *maps_[*earlier_index];
    Map& later = *maps_[later_index];
    {
      std::scoped_lock lock(earlier.mutex, later.mutex);
      if (!later.metric || earlier.scale_contradicted || later.scale_contradicted) continue;
      const auto earlier_span = time_span(earlier), later_span = time_span(later);
      if (!earlier_span || !later_span ||
          later_span->first - earlier_span->second > settings_.join_maps_within_s ||
          !MeasuredDisplacementBetween(earlier_span->second, later_span->first))
        continue;
      // The later map's frames, settled to its current scale, now follow the earlier map.
      for (FrameRecord& r : frames_) {
        if (r.map == later_index) {
          for (uint64_t g = r.map_generation; g < later.generation(); ++g)
            r.cam_from_reference.translation() *= later.transforms()[static_cast<size_t>(g)].scale;
          r.map = *earlier_index;
          r.map_generation = earlier.generation();
        } else if (r.map > later_index) {
          --r.map;
        }
      }
      ModuleLogger("slam")->info("map {} joined to map {} across a {:.2f} s gap", later_index,
                                 *earlier_index, later_span->first - earlier_span->second);
      earlier.Absorb(later);
    }
    maps_.erase(maps_.begin() + static_cast<long>(later_index));
    std::lock_guard lock(summary_mutex_);
    ++summary_.maps_joined;
  }
  mapper_.SetMap(maps_.back().get());
}

void Slam::EmptyCurrentMap() {
  maps_.back() = std::make_unique<Map>(NextPointId());
  mapper_.SetMap(maps_.back().get());
}

void Slam::DiscardCurrentMap() {
  mapper_.WaitIdle();
  const size_t index = maps_.size() - 1;
  const size_t frames = DropFrames(index, -std::numeric_limits<double>::infinity());
  ModuleLogger("slam")->warn(
      "map {} discarded: its path does not fit the telemetry's ({} frames, {} keyframes)", index,
      frames, maps_.back()->Counters().keyframes);
  EmptyCurrentMap();
  tracker_.ForgetMap();
  scale_total_ = 1;
  current_map_misshapen_ = false;  // the flag was the discarded map's
  std::lock_guard lock(summary_mutex_);
  ++summary_.young_maps_discarded;
}

size_t Slam::DropFrames(size_t map_index, double since_t_s) {
  std::lock_guard lock(summary_mutex_);
  return std::erase_if(frames_, [&](const FrameRecord& r) {
    if (r.map != map_index || r.t_s < since_t_s) return false;
    --summary_.tracked;
    CountUnplaced(r.index, &SlamSummary::lost);
    return true;
  });
}

void Slam::CountUnplaced(int64_t frame_index, int64_t SlamSummary::*count) {
  ++(summary_.*count);
  counted_in_[frame_index] = count;
  // Well past the frames the tracker holds: they will not be placed.
  constexpr int64_t kCountsKeptFrames = 600;
  if (counted_in_.size() > static_cast<size_t>(kCountsKeptFrames)) {
    std::erase_if(counted_in_,
                  [&](const auto& entry) { return entry.first < frame_index - kCountsKeptFrames; });
  }
}

void Slam::StartNewMap() {
  mapper_.WaitIdle();
  maps_.push_back(std::make_unique<Map>(NextPointId()));
  mapper_.SetMap(maps_.back().get());
  tracker_.Reset();
  scale_total_ = 1;
  std::lock_guard lock(summary_mutex_);
  ++summary_.maps;
}

uint64_t Slam::NextPointId() const {
  std::lock_guard lock(maps_.back()->mutex);
  return maps_.back()->next_point_id();
}

TrackResult Slam::Track(const Frame& frame) {
  const auto start = std::chrono::steady_clock::now();
  TrackResult result;
  result.frame_index = frame.index;
  result.t_s = ToSeconds(frame.t);
  TrackingFrame tracking;
  tracking.index = frame.index;
  tracking.t_s = result.t_s;
  tracking.features = orb_.Extract(frame.gray);
  if (current_map_misshapen_) {
    DiscardCurrentMap();
    result.map_discarded = true;
  }

  // A new map when relocalisation keeps failing, or soon where the telemetry says the camera
  // keeps looking at what the map has never seen (a few frames, so that one blurred frame
  // matching nothing does not split the map), or at once when the lost map is a few seconds'
  // worth of keyframes: a fresh start gives more than waiting to find so little again.
  constexpr double kUnmappedForS = 0.3;
  constexpr size_t kKeyFramesOfATinyMap = 10;
  const bool lost = tracker_.state() == TrackingState::kLost;
  bool tiny = false;
  if (lost) {
    std::lock_guard lock(maps_.back()->mutex);
    tiny = maps_.back()->Counters().keyframes <= kKeyFramesOfATinyMap;
  }
  if (lost && (tiny || result.t_s - tracker_.lost_since_s() >= settings_.new_map_after_lost_s ||
               tracker_.unmapped_for_s() >= kUnmappedForS)) {
    StartNewMap();
    result.new_map = true;
  }
  const TrackingState before = tracker_.state();
  TrackingOutcome outcome = tracker_.Track(*maps_.back(), tracking);
  if (outcome.contradicted_since_s) {
    // What this map tracked since then was placed at a wrong scale: not kept, and a new map.
    DropFrames(maps_.size() - 1, *outcome.contradicted_since_s);
    {
      std::lock_guard lock(maps_.back()->mutex);
      maps_.back()->scale_contradicted = true;
    }
    StartNewMap();
    result.new_map = true;
    result.scale_contradicted = true;
  }
  if (outcome.discard_map) {
    mapper_.WaitIdle();
    EmptyCurrentMap();
  }
  // Tracking time ends here: waiting for the mapper (offline mode) is not tracking.
  result.tracking_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (settings_.wait_for_mapping && outcome.keyframe) mapper_.WaitIdle();

  Map& map = *maps_.back();
  result.state = outcome.state;
  result.keyframe = outcome.keyframe;
  result.relocalised = outcome.relocalised;
  result.initialised = outcome.initialised_now;
  result.map_index = static_cast<int>(maps_.size()) - 1;
  if (outcome.state == TrackingState::kOk) {
    std::lock_guard lock(map.mutex);
    // The frames before this one it placed now (from the first keyframe on), and the start's
    // frames matched again (their entries replaced, their views given again).
    const auto place_earlier = [&](TrackingFrame& placed) {
      TrackResult& earlier = result.earlier.emplace_back();
      earlier.frame_index = placed.index;
      earlier.t_s = placed.t_s;
      earlier.state = TrackingState::kOk;
      earlier.map_index = result.map_index;
      Record(map, placed, map.KeyFrames().front(), earlier);
    };
    for (TrackingFrame& waited : outcome.tracked_before) place_earlier(waited);
    for (TrackingFrame& again : outcome.rematched) {
      const auto old = std::find_if(frames_.rbegin(), frames_.rend(),
                                    [&](const FrameRecord& r) { return r.index == again.index; });
      if (old != frames_.rend()) frames_.erase(std::next(old).base());
      place_earlier(again);
    }
    // The trajectory entry follows the newest keyframe, its neighbour in time: the tracker's
    // reference, the keyframe sharing the most points, may come from an earlier pass over the
    // same place, which closing the loop moves by another correction.
    Record(map, tracking, tracker_.last_keyframe(), result);
  }

  std::lock_guard lock(summary_mutex_);
  ++summary_.frames;
  for (const TrackResult& earlier : result.earlier) {
    const auto counted = counted_in_.find(earlier.frame_index);
    if (counted == counted_in_.end()) continue;  // counted long ago: it stays so
    --(summary_.*counted->second);
    ++summary_.tracked;
    counted_in_.erase(counted);
  }
  summary_.tracking_ms.push_back(result.tracking_ms);
  if (outcome.relocalised) ++summary_.relocalisations;
  summary_.relocalisations_refused = tracker_.relocalisations_refused();
  if (outcome.initialised_now && summary_.initialised_frame < 0) {
    summary_.initialised_frame = frame.index;
    summary_.initialised_t_s = result.t_s;
  }
  if (outcome.contradicted_since_s) ++summary_.scale_contradictions;
  if (outcome.state == TrackingState::kOk)
    ++summary_.tracked;
  else if (outcome.state == TrackingState::kLost || before != TrackingState::kNotInitialised)
    CountUnplaced(frame.index, &SlamSummary::lost);
  else
    CountUnplaced(frame.index, &SlamSummary::before_initialisation);
  return result;
}

void Slam::Record(const Map& map, TrackingFrame& tracking, KeyFrame* reference,
                  TrackResult& result) {
  // The mapper may have moved the map (a scale correction) since the tracker let go of it.
  for (uint64_t g = tracker_.seen_generation(); g < map.generation(); ++g)
    tracking.cam_from_world =
        TransformCamFromWorld(tracking.cam_from_world, map.transforms()[static_cast<size_t>(g)]);
  result.has_pose = true;
  result.world_from_cam = tracking.cam_from_world.inverse();
  result.metric = map.metric;
  for (size_t i = 0; i < tracking.points.size(); ++i) {
    const MapPoint* p = tracking.points[i];
    if (p == nullptr || p->bad) continue;
    const cv::Point2f& px = tracking.features.distorted_px[i];
    result.points.push_back({p->id, p->position_world, Eigen::Vector2d(px.x, px.y)});
  }
  if (reference != nullptr)
    frames_.push_back({result.frame_index, result.t_s, maps_.size() - 1, reference,
                       tracking.cam_from_world * reference->CamFromWorld().inverse(),
                       map.generation(), reference->scale_correction});
}

TelemetryTerms Slam::Telemetry() const {
  return {[this](double from_t_s, double to_t_s) {
            return MeasuredDisplacementBetween(from_t_s, to_t_s);
          },
          [this](double t_s) { return MeasuredHeightAt(t_s); },
          settings_.telemetry_heading_sigma_deg > 0
              ? HeadingSource([this](double t_s) { return MeasuredHeadingAt(t_s); })
              : HeadingSource{}};
}

std::optional<MeasuredDisplacement> Slam::MeasuredDisplacementBetween(double from_t_s,
                                                                      double to_t_s) const {
  std::lock_guard lock(telemetry_mutex_);
  const auto from = telemetry_.PositionAt(from_t_s, velocity_bias_m_s_),
             to = telemetry_.PositionAt(to_t_s, velocity_bias_m_s_);
  const auto heading_from = telemetry_.HeadingIntegralAt(from_t_s),
             heading_to = telemetry_.HeadingIntegralAt(to_t_s);
  if (!from || !to || !heading_from || !heading_to) return std::nullopt;
  // The dead reckoning wanders as a random walk (kDeadReckoningWalkM, 2 cm over a second), over
  // the fraction of a second its errors hold for at least. The images' drift is not the
  // independent noise their reprojection terms claim, so they would outweigh it: the terms
  // take half the walk (1 cm measured better than 2 on the bench's corridor and passage
  // flights). The height is measured directly.
  constexpr double kWalkM = kDeadReckoningWalkM / 2, kMinCorrelatedS = 0.25;
  const double sigma_xy_m = kWalkM * std::sqrt(std::max(to_t_s - from_t_s, kMinCorrelatedS));
  MeasuredDisplacement measured;
  measured.displacement_m = *to - *from;
  measured.sigma_m = Eigen::Vector3d(sigma_xy_m, sigma_xy_m, 0.015);
  measured.bias_m_s = velocity_bias_m_s_;
  measured.heading_integral_s = *heading_to - *heading_from;
  return measured;
}

std::optional<MeasuredHeight> Slam::MeasuredHeightAt(double t_s) const {
  if (settings_.telemetry_height_sigma_m <= 0) return std::nullopt;
  std::lock_guard lock(telemetry_mutex_);
  const auto position = telemetry_.PositionAt(t_s);
  if (!position) return std::nullopt;
  return MeasuredHeight{position->z(), settings_.telemetry_height_sigma_m};
}

std::optional<MeasuredHeading> Slam::MeasuredHeadingAt(double t_s) const {
  // A camera looking within 30 degrees of straight up or down has no heading to speak of.
  constexpr double kMinHorizontalAxis = 0.5;
  std::lock_guard lock(telemetry_mutex_);
  const auto world_from_body = telemetry_.RotationAt(t_s);
  if (!world_from_body) return std::nullopt;
  const Eigen::Vector3d axis_world =
      *world_from_body * camera_profile_.body_from_cam.linear() * Eigen::Vector3d::UnitZ();
  if (axis_world.head<2>().norm() < kMinHorizontalAxis) return std::nullopt;
  return MeasuredHeading{std::atan2(axis_world.y(), axis_world.x()),
                         settings_.telemetry_heading_sigma_deg * M_PI / 180};
}

void Slam::AlignWithTelemetry(Map& map) {
  if (settings_.scale == "none") return;
  std::vector<KeyframePose> poses;
  bool metric = false;
  {
    std::lock_guard lock(map.mutex);
    metric = map.metric;
    if (settings_.scale == "initialisation" && metric) return;
    std::vector<KeyFrame*> keyframes = map.KeyFrames();
    const size_t window = static_cast<size_t>(settings_.scale_window_keyframes);
    if (settings_.scale == "initialisation") {
      if (keyframes.size() < 2) return;
      keyframes.resize(2);
    } else if (keyframes.size() > window) {
      keyframes.erase(keyframes.begin(), keyframes.end() - static_cast<long>(window));
    }
    for (KeyFrame* kf : keyframes) poses.push_back({kf->t_s, kf->cam_from_world.inverse()});
  }
  const std::optional<AlignmentAnchor> anchor = AnchorBefore(map);
  const Eigen::Matrix3d body_from_cam = camera_profile_.body_from_cam.linear();
  std::optional<AlignmentEstimate> estimate;
  {
    std::lock_guard lock(telemetry_mutex_);
    if (settings_.scale == "initialisation") {
      estimate = EstimateFromTwoKeyframes(poses[0], poses[1], telemetry_, body_from_cam);
    } else {
      AlignmentSettings alignment;
      alignment.min_path_m = settings_.scale_min_path_m;
      alignment.bias_sigma_m_s = settings_.telemetry_bias_sigma_m_s;
      alignment.anchor = anchor;
      alignment.video_delay_search_s = settings_.video_delay_search_s;
      estimate = EstimateWindowAlignment(poses, telemetry_, body_from_cam, alignment);
    }
  }
  if (!estimate) return;
  const Similarity3& s = estimate->world_T_from_slam;
  const double relative_sigma = estimate->scale_sigma / s.scale;
  const bool confident =
      settings_.scale == "initialisation" || relative_sigma <= kMaxRelativeScaleSigma;
  const double rotation_change_deg = Eigen::AngleAxisd(s.rotation).angle() * 180 / M_PI;
  const bool worth_it = !metric || std::abs(s.scale - 1) > kMinScaleChange ||
                        rotation_change_deg > kMinRotationChangeDeg || s.translation.norm() > 0.01;
  // A metric map drifts slowly; a window that asks for a large jump holds a bad track or bad
  // telemetry, and the map is left as it is.
  const bool plausible = !metric || (std::abs(s.scale - 1) <= kMaxScaleJump &&
                                     rotation_change_deg <= kMaxRotationJumpDeg);
  const bool apply = confident && worth_it && plausible;
  // A young map the telemetry's path fits this badly was built from a bad start (a
  // low-parallax initialisation while the drone turns puts its first points at wrong depths,
  // and the camera then seems to move a fraction of what it does): better begun again than
  // kept as a distorted corner of the map.
  if (!metric && estimate->keyframes >= kMisshapenMinKeyframes &&
      relative_sigma > kMisshapenRelativeScaleSigma)
    current_map_misshapen_ = true;
  if (apply) {
    std::lock_guard lock(map.mutex);
    map.Transform(s);
    map.metric = true;
    scale_total_ = scale_total_ * s.scale;
  }
  if (confident) {
    std::lock_guard telemetry_lock(telemetry_mutex_);
    velocity_bias_m_s_ = estimate->velocity_bias_m_s;
    telemetry_.SetVideoDelay(estimate->video_delay_s);
  }
  ModuleLogger("slam")->debug(
      "alignment at {:.2f} s: scale x{:.4f} (sigma {:.2f} %), velocity bias forward {:+.4f} "
      "left {:+.4f} m/s, video delay {:.3f} s over {} keyframes{}",
      poses.back().t_s, s.scale, 100 * relative_sigma, estimate->velocity_bias_m_s.x(),
      estimate->velocity_bias_m_s.y(), estimate->video_delay_s, estimate->keyframes,
      apply ? "" : ", not applied");
  std::lock_guard lock(summary_mutex_);
  if (confident) summary_.video_delay_s = estimate->video_delay_s;
  if (confident && !plausible) ++summary_.scale_corrections_refused;
  summary_.scale.push_back(
      {poses.back().t_s, apply ? scale_total_.load() : scale_total_.load() * s.scale,
       relative_sigma, estimate->rotation_spread_deg, estimate->keyframes, apply});
}

std::optional<size_t> Slam::LatestMetricMapBefore(size_t index) const {
  for (size_t earlier = index; earlier-- > 0;) {
    std::lock_guard lock(maps_[earlier]->mutex);
    if (maps_[earlier]->metric && maps_[earlier]->Counters().keyframes > 0) return earlier;
  }
  return std::nullopt;
}

std::optional<AlignmentAnchor> Slam::AnchorBefore(const Map& map) const {
  const auto it = std::find_if(maps_.begin(), maps_.end(),
                               [&](const std::unique_ptr<Map>& m) { return m.get() == &map; });
  const std::optional<size_t> earlier =
      LatestMetricMapBefore(static_cast<size_t>(it - maps_.begin()));
  if (!earlier) return std::nullopt;
  const Map& anchor_map = *maps_[*earlier];
  std::lock_guard lock(anchor_map.mutex);
  if (anchor_map.scale_contradicted) return std::nullopt;
  const KeyFrame* last = anchor_map.KeyFrames().back();
  return AlignmentAnchor{last->t_s, last->CentreWorld()};
}

std::vector<size_t> Slam::ExportedMaps() const {
  std::vector<size_t> metric;
  for (size_t i = 0; i < maps_.size(); ++i) {
    std::lock_guard lock(maps_[i]->mutex);
    if (maps_[i]->metric) metric.push_back(i);
  }
  if (metric.empty()) return {maps_.size() - 1};
  return metric;
}

MapSnapshot Slam::map_snapshot() const {
  MapSnapshot snapshot;
  snapshot.map_index = static_cast<int>(maps_.size()) - 1;
  snapshot.metric = true;
  for (size_t index : ExportedMaps()) {
    const Map& map = *maps_[index];
    std::lock_guard lock(map.mutex);
    snapshot.metric = snapshot.metric && map.metric;
    for (const KeyFrame* kf : map.KeyFrames())
      snapshot.keyframes.push_back({kf->t_s, kf->cam_from_world.inverse()});
    for (const MapPoint* p : map.Points())
      snapshot.points.push_back(
          {p->id, p->position_world, static_cast<int>(p->observations.size())});
  }
  std::sort(snapshot.keyframes.begin(), snapshot.keyframes.end(),
            [](const StampedPose& a, const StampedPose& b) { return a.t_s < b.t_s; });
  return snapshot;
}

Trajectory Slam::KeyFrameTrajectory() const { return map_snapshot().keyframes; }

Trajectory Slam::FrameTrajectory() const {
  Trajectory out;
  for (size_t index : ExportedMaps()) {
    const Map& map = *maps_[index];
    std::lock_guard lock(map.mutex);
    for (const FrameRecord& r : frames_) {
      if (r.map != index) continue;
      Eigen::Isometry3d cam_from_reference = r.cam_from_reference;
      for (uint64_t g = r.map_generation; g < map.generation(); ++g)
        cam_from_reference.translation() *= map.transforms()[static_cast<size_t>(g)].scale;
      cam_from_reference.translation() *= r.reference->scale_correction / r.reference_scale;
      out.push_back({r.t_s, (cam_from_reference * r.reference->CamFromWorld()).inverse()});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const StampedPose& a, const StampedPose& b) { return a.t_s < b.t_s; });
  return out;
}

SlamSummary Slam::Summary() const {
  SlamSummary summary;
  {
    std::lock_guard lock(summary_mutex_);
    summary = summary_;
  }
  for (size_t index : ExportedMaps()) {
    const Map& map = *maps_[index];
    std::lock_guard lock(map.mutex);
    const MapCounters counters = map.Counters();
    summary.keyframes += counters.keyframes;
    summary.points += counters.points;
  }
  summary.mapping = mapper_.Stats();
  return summary;
}

}  // namespace amaius::slam
