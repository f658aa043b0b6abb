#include "slam/local_mapper.h"

#include <chrono>
#include <cmath>
#include <set>

#include "core/logging.h"
#include "slam/matcher.h"
#include "slam/two_view_geometry.h"

namespace amaius::slam {

LocalMapper::LocalMapper(const SlamSettings& settings, const Pinhole& camera,
                         const OrbExtractor& orb, AfterKeyFrame after_keyframe,
                         TelemetryTerms telemetry)
    : settings_(settings),
      camera_(camera),
      orb_(orb),
      after_keyframe_(std::move(after_keyframe)),
      telemetry_(std::move(telemetry)),
      log_(ModuleLogger("slam")) {}

void LocalMapper::Run() {
  while (true) {
    KeyFrame* keyframe = nullptr;
    {
      std::unique_lock lock(queue_mutex_);
      queue_changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_ && queue_.empty()) return;
      keyframe = queue_.front();
      queue_.pop_front();
      busy_ = true;
      stats_.queue_length.push_back(static_cast<int>(queue_.size()));
    }
    const auto start = std::chrono::steady_clock::now();
    Process(keyframe);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    {
      std::lock_guard lock(queue_mutex_);
      stats_.keyframe_ms.push_back(ms);
      busy_ = false;
    }
    queue_changed_.notify_all();
  }
}

void LocalMapper::Stop() {
  {
    std::lock_guard lock(queue_mutex_);
    stop_ = true;
  }
  queue_changed_.notify_all();
}

void LocalMapper::SetMap(Map* map) {
  std::lock_guard lock(queue_mutex_);
  map_ = map;
  recent_points_.clear();
}

void LocalMapper::Enqueue(std::initializer_list<KeyFrame*> keyframes) {
  {
    std::lock_guard lock(queue_mutex_);
    queue_.insert(queue_.end(), keyframes);
    abort_ba_ = true;
  }
  queue_changed_.notify_all();
}

bool LocalMapper::Idle() const {
  std::lock_guard lock(queue_mutex_);
  return queue_.empty() && !busy_;
}

void LocalMapper::WaitIdle() {
  std::unique_lock lock(queue_mutex_);
  queue_changed_.wait(lock, [&] { return (queue_.empty() && !busy_) || stop_; });
}

size_t LocalMapper::QueueLength() const {
  std::lock_guard lock(queue_mutex_);
  return queue_.size();
}

LocalMappingStats LocalMapper::Stats() const {
  std::lock_guard lock(queue_mutex_);
  return stats_;
}

void LocalMapper::Process(KeyFrame* keyframe) {
  abort_ba_ = false;
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  auto t0 = Clock::now();
  double triangulate_ms = 0, fuse_ms = 0, ba_ms = 0, cull_ms = 0;
  BaReport ba_report;
  {
    std::lock_guard lock(map_->mutex);
    if (keyframe->bad) return;
    for (MapPoint* point : keyframe->points) {
      if (point == nullptr || point->bad) continue;
      map_->UpdatePointAppearance(point, orb_);
      // Points the keyframe made at initialisation are new too.
      if (point->first_keyframe_id == keyframe->id) recent_points_.push_back(point);
    }
    map_->UpdateConnections(keyframe);
    CullRecentPoints(keyframe);
    map_->FreeRetiredPoints();  // recent_points_ holds no bad point now
  }
  const double insert_ms = ms_since(t0);
  t0 = Clock::now();
  CreateNewPoints(keyframe);
  triangulate_ms = ms_since(t0);
  if (QueueLength() == 0) {
    t0 = Clock::now();
    FuseWithNeighbours(keyframe);
    fuse_ms = ms_since(t0);
  }
  if (QueueLength() == 0) {
    LocalBaSettings ba{settings_.local_ba_iterations, settings_.local_ba_max_s};
    t0 = Clock::now();
    if (map_->Counters().keyframes > 2 && ba.max_iterations > 0)
      ba_report = LocalBundleAdjustment(*map_, keyframe, camera_, orb_, ba, &abort_ba_, telemetry_);
    ba_ms = ms_since(t0);
    t0 = Clock::now();
    CullKeyFrames(keyframe);
    cull_ms = ms_since(t0);
  }
  if (after_keyframe_) after_keyframe_(*map_, keyframe);
  log_->debug(
      "keyframe {}: insert {:.0f} ms, triangulate {:.0f} ms, fuse {:.0f} ms, BA {:.0f} ms ({} "
      "free, {} fixed, "
      "{} points, {} observations, {} displacements, {} heights), culling {:.0f} ms",
      keyframe->id, insert_ms, triangulate_ms, fuse_ms, ba_ms, ba_report.keyframes,
      ba_report.fixed_keyframes, ba_report.points, ba_report.observations, ba_report.displacements,
      ba_report.heights, cull_ms);
}

void LocalMapper::CullRecentPoints(KeyFrame* keyframe) {
  for (auto it = recent_points_.begin(); it != recent_points_.end();) {
    MapPoint* point = *it;
    const uint64_t age = keyframe->id - point->first_keyframe_id;
    if (point->bad) {
      it = recent_points_.erase(it);
    } else if (point->FoundRatio() < 0.25 || (age >= 2 && point->observations.size() <= 2)) {
      map_->ErasePoint(point);
      ++stats_.points_culled;
      it = recent_points_.erase(it);
    } else if (age >= 3) {
      it = recent_points_.erase(it);
    } else {
      ++it;
    }
  }
}

void LocalMapper::CreateNewPoints(KeyFrame* keyframe) {
  std::vector<KeyFrame*> neighbours;
  {
    std::lock_guard lock(map_->mutex);
    neighbours = keyframe->BestCovisible(20);
  }
  const MatchContext context{camera_, orb_};
  const double ratio_factor = 1.5 * orb_.scale_factor();
  for (KeyFrame* neighbour : neighbours) {
    if (QueueLength() > 0 && neighbour != neighbours.front()) break;
    std::lock_guard lock(map_->mutex);
    if (neighbour->bad || keyframe->bad) continue;
    const Eigen::Isometry3d T1 = keyframe->cam_from_world, T2 = neighbour->cam_from_world;
    const Eigen::Vector3d c1 = keyframe->CentreWorld(), c2 = neighbour->CentreWorld();
    if ((c2 - c1).norm() / neighbour->MedianDepth() < 0.01) continue;  // too short a baseline
    const Eigen::Matrix3d F21 = FundamentalFromPoses(camera_, T1, T2);
    for (auto [i1, i2] : SearchForTriangulation(context, *keyframe, *neighbour, F21)) {
      const auto u1 = static_cast<size_t>(i1), u2 = static_cast<size_t>(i2);
      if (keyframe->points[u1] != nullptr || neighbour->points[u2] != nullptr) continue;
      const Eigen::Vector2d& x1 = keyframe->features.points_px[u1];
      const Eigen::Vector2d& x2 = neighbour->features.points_px[u2];
      const Eigen::Vector3d ray1 = T1.linear().transpose() * camera_.Unproject(x1);
      const Eigen::Vector3d ray2 = T2.linear().transpose() * camera_.Unproject(x2);
      const double cos_rays = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
      if (cos_rays <= 0 || cos_rays >= 0.9998) continue;
      const auto point = Triangulate(camera_, x1, x2, T1, T2);
      if (!point || !point->allFinite()) continue;
      const Eigen::Vector3d p1 = T1 * *point, p2 = T2 * *point;
      if (p1.z() <= 0 || p2.z() <= 0) continue;
      const int l1 = keyframe->features.levels[u1], l2 = neighbour->features.levels[u2];
      if ((camera_.Project(p1) - x1).squaredNorm() > kChi2Mono * orb_.sigma2(l1)) continue;
      if ((camera_.Project(p2) - x2).squaredNorm() > kChi2Mono * orb_.sigma2(l2)) continue;
      const double d1 = (*point - c1).norm(), d2 = (*point - c2).norm();
      if (d1 <= 0 || d2 <= 0) continue;
      const double ratio_distance = d2 / d1, ratio_octave = orb_.scale(l1) / orb_.scale(l2);
      if (ratio_distance * ratio_factor < ratio_octave ||
          ratio_distance > ratio_octave * ratio_factor)
        continue;
      MapPoint* created = map_->AddPoint(*point, keyframe);
      map_->AddObservation(created, keyframe, i1);
      map_->AddObservation(created, neighbour, i2);
      map_->UpdatePointAppearance(created, orb_);
      recent_points_.push_back(created);
      ++stats_.points_created;
    }
  }
}

void LocalMapper::FuseWithNeighbours(KeyFrame* keyframe) {
  const MatchContext context{camera_, orb_};
  std::lock_guard lock(map_->mutex);
  std::set<KeyFrame*, ById> targets;
  for (KeyFrame* first : keyframe->BestCovisible(20)) {
    if (first->bad) continue;
    targets.insert(first);
    for (KeyFrame* second : first->BestCovisible(5))
      if (!second->bad && second != keyframe) targets.insert(second);
  }
  std::vector<MapPoint*> own;
  for (MapPoint* p : keyframe->points)
    if (p != nullptr && !p->bad) own.push_back(p);
  std::set<MapPoint*, ById> theirs_set;
  std::vector<MapPoint*> theirs;
  for (KeyFrame* target : targets) {
    stats_.points_fused += Fuse(context, *map_, *target, own, 3);
    for (MapPoint* p : target->points)
      if (p != nullptr && !p->bad && theirs_set.insert(p).second) theirs.push_back(p);
  }
  stats_.points_fused += Fuse(context, *map_, *keyframe, theirs, 3);
  for (MapPoint* p : keyframe->points)
    if (p != nullptr && !p->bad) map_->UpdatePointAppearance(p, orb_);
  map_->UpdateConnections(keyframe);
}

void LocalMapper::CullKeyFrames(KeyFrame* keyframe) {
  std::lock_guard lock(map_->mutex);
  // A keyframe is redundant when 90 % of its points are seen by at least three other
  // keyframes at the same or a finer scale.
  for (KeyFrame* candidate : keyframe->BestCovisible(100)) {
    if (candidate->bad || candidate == map_->keyframe_origin() || candidate == keyframe) continue;
    int points = 0, redundant = 0;
    for (size_t i = 0; i < candidate->points.size(); ++i) {
      MapPoint* p = candidate->points[i];
      if (p == nullptr || p->bad) continue;
      ++points;
      if (p->observations.size() <= 3) continue;
      const int level = candidate->features.levels[i];
      int seen = 0;
      for (auto& [other, index] : p->observations) {
        if (other == candidate) continue;
        if (other->features.levels[static_cast<size_t>(index)] <= level + 1 && ++seen >= 3) break;
      }
      if (seen >= 3) ++redundant;
    }
    if (points > 0 && redundant > 0.9 * points) {
      map_->EraseKeyFrame(candidate);
      ++stats_.keyframes_culled;
    }
  }
}

}  // namespace amaius::slam
