#include "slam/map.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace amaius::slam {

int MapPoint::PredictLevel(double distance_m, const OrbExtractor& orb) const {
  if (distance_m <= 0) return 0;
  const double ratio = max_distance_m / distance_m;
  int level = static_cast<int>(std::ceil(std::log(ratio) / std::log(orb.scale_factor())));
  return std::clamp(level, 0, orb.levels() - 1);
}

Eigen::Isometry3d KeyFrame::CamFromWorld() const {
  if (!bad || parent == nullptr) return cam_from_world;
  return cam_from_parent * parent->CamFromWorld();
}

std::vector<KeyFrame*> KeyFrame::BestCovisible(size_t n) const {
  return {covisible_by_weight.begin(),
          covisible_by_weight.begin() + static_cast<long>(std::min(n, covisible_by_weight.size()))};
}

int KeyFrame::TrackedPoints(int min_observations) const {
  int count = 0;
  for (const MapPoint* p : points)
    if (p != nullptr && !p->bad && static_cast<int>(p->observations.size()) >= min_observations)
      ++count;
  return count;
}

double KeyFrame::MedianDepth() const {
  std::vector<double> depths;
  for (const MapPoint* p : points)
    if (p != nullptr && !p->bad) depths.push_back((cam_from_world * p->position_world).z());
  if (depths.empty()) return 1;
  std::nth_element(depths.begin(), depths.begin() + static_cast<long>(depths.size() / 2),
                   depths.end());
  return depths[depths.size() / 2];
}

KeyFrame* Map::AddKeyFrame(std::unique_ptr<KeyFrame> keyframe) {
  keyframe->id = next_keyframe_id_++;
  KeyFrame* raw = keyframe.get();
  keyframes_[raw->id] = std::move(keyframe);
  if (origin_ == nullptr) origin_ = raw;
  // The parent is the keyframe before it in time, not its strongest covisible one, which may
  // be from an earlier pass over the same place that closing the loop moves by another
  // correction: a culled keyframe's pose stays relative to its parent.
  raw->parent = newest_;
  newest_ = raw;
  return raw;
}

MapPoint* Map::AddPoint(const Eigen::Vector3d& position_world, KeyFrame* reference) {
  auto point = std::make_unique<MapPoint>();
  point->id = next_point_id_++;
  point->position_world = position_world;
  point->reference = reference;
  point->first_keyframe_id = reference != nullptr ? reference->id : 0;
  MapPoint* raw = point.get();
  points_[raw->id] = std::move(point);
  return raw;
}

void Map::AddObservation(MapPoint* point, KeyFrame* keyframe, int keypoint) {
  auto [observation, added] = point->observations.try_emplace(keyframe, keypoint);
  if (!added && observation->second != keypoint) {
    point->held_twice = true;  // the earlier keypoint keeps it too, unrecorded
    observation->second = keypoint;
  }
  keyframe->points[static_cast<size_t>(keypoint)] = point;
}

void Map::EraseObservation(MapPoint* point, KeyFrame* keyframe) {
  auto it = point->observations.find(keyframe);
  if (it == point->observations.end()) return;
  keyframe->points[static_cast<size_t>(it->second)] = nullptr;
  point->observations.erase(it);
  if (point->reference == keyframe && !point->observations.empty())
    point->reference = point->observations.begin()->first;
  if (point->observations.size() <= 2) ErasePoint(point);
}

void Map::ErasePoint(MapPoint* point) {
  if (point->bad) return;
  point->bad = true;
  Retire(*point);
  for (auto& [keyframe, index] : point->observations)
    keyframe->points[static_cast<size_t>(index)] = nullptr;
  point->observations.clear();
}

void Map::Replace(MapPoint* old_point, MapPoint* new_point) {
  if (old_point == new_point || old_point->bad) return;
  for (auto& [keyframe, index] : old_point->observations) {
    if (new_point->observations.count(keyframe) == 0) {
      new_point->observations[keyframe] = index;
      keyframe->points[static_cast<size_t>(index)] = new_point;
    } else {
      keyframe->points[static_cast<size_t>(index)] = nullptr;
    }
  }
  new_point->visible += old_point->visible;
  new_point->found += old_point->found;
  old_point->observations.clear();
  old_point->bad = true;
  old_point->replaced_by = new_point;
  Retire(*old_point);
}

size_t Map::FreeRetiredPoints() {
  // A point the tracker's frame held when it went bad is gone from its frames once the next
  // frame has begun (one frame of margin). A point goes bad before the one that replaced it,
  // so a chain of replacements is freed from its start.
  size_t freed = 0;
  while (!retired_.empty() && retired_.front().tracked_frame + 2 <= tracked_frames_) {
    const auto it = points_.find(retired_.front().point_id);
    retired_.pop_front();
    if (it == points_.end() || it->second->held_twice) continue;
    points_.erase(it);
    ++freed;
  }
  return freed;
}

void Map::Absorb(Map& later) {
  // Ids shifted by one offset keep their order, so the by-id containers stay sorted.
  const uint64_t keyframe_id_offset = next_keyframe_id_;
  for (auto& [id, keyframe] : later.keyframes_) {
    keyframe->id += keyframe_id_offset;
    if (keyframe->parent == nullptr) keyframe->parent = newest_;
    keyframes_[keyframe->id] = std::move(keyframe);
  }
  for (auto& [id, point] : later.points_) {
    point->first_keyframe_id += keyframe_id_offset;
    points_[id] = std::move(point);
  }
  for (const Retired& retired : later.retired_)
    retired_.push_back({tracked_frames_, retired.point_id});
  next_keyframe_id_ += later.next_keyframe_id_;
  next_point_id_ = std::max(next_point_id_, later.next_point_id_);
  if (later.newest_ != nullptr) newest_ = later.newest_;
  later.keyframes_.clear();
  later.points_.clear();
  later.retired_.clear();
  later.origin_ = later.newest_ = nullptr;
}

void Map::EraseKeyFrame(KeyFrame* keyframe) {
  if (keyframe == origin_ || keyframe->bad) return;
  for (auto& [other, weight] : keyframe->covisibility) {
    other->covisibility.erase(keyframe);
    auto& list = other->covisible_by_weight;
    list.erase(std::remove(list.begin(), list.end(), keyframe), list.end());
  }
  for (size_t i = 0; i < keyframe->points.size(); ++i)
    if (MapPoint* p = keyframe->points[i]; p != nullptr) EraseObservation(p, keyframe);
  // Its nearest good ancestor adopts it, and its children follow.
  KeyFrame* parent = keyframe->parent;
  while (parent != nullptr && parent->bad) parent = parent->parent;
  if (parent == nullptr) parent = origin_;
  // Good children move to the new parent; culled ones keep theirs, since their pose is
  // stored relative to it (and it stays resolvable through its own parent).
  for (auto& [id, other] : keyframes_)
    if (other->parent == keyframe && !other->bad) other->parent = parent;
  keyframe->parent = parent;
  keyframe->cam_from_parent = keyframe->cam_from_world * parent->cam_from_world.inverse();
  keyframe->covisibility.clear();
  keyframe->covisible_by_weight.clear();
  keyframe->bad = true;
  keyframe->features = Features{};
  keyframe->points.clear();
}

void Map::UpdateConnections(KeyFrame* keyframe) {
  std::map<KeyFrame*, int, ById> counts;
  for (const MapPoint* p : keyframe->points) {
    if (p == nullptr || p->bad) continue;
    for (const auto& [other, index] : p->observations)
      if (other != keyframe) ++counts[other];
  }
  constexpr int kMinWeight = 15;
  std::vector<std::pair<int, KeyFrame*>> edges;
  KeyFrame* best = nullptr;
  int best_weight = 0;
  for (auto& [other, weight] : counts) {
    if (weight > best_weight) {
      best_weight = weight;
      best = other;
    }
    if (weight >= kMinWeight) edges.emplace_back(weight, other);
  }
  if (edges.empty() && best != nullptr) edges.emplace_back(best_weight, best);
  std::stable_sort(edges.begin(), edges.end(), [](auto& a, auto& b) { return a.first > b.first; });
  for (KeyFrame* old : keyframe->covisible_by_weight) {
    old->covisibility.erase(keyframe);
    auto& list = old->covisible_by_weight;
    list.erase(std::remove(list.begin(), list.end(), keyframe), list.end());
  }
  keyframe->covisibility.clear();
  keyframe->covisible_by_weight.clear();
  for (auto& [weight, other] : edges) {
    keyframe->covisibility[other] = weight;
    keyframe->covisible_by_weight.push_back(other);
    other->covisibility[keyframe] = weight;
    auto& list = other->covisible_by_weight;
    list.push_back(keyframe);
    std::stable_sort(list.begin(), list.end(), [other](KeyFrame* a, KeyFrame* b) {
      return other->covisibility[a] > other->covisibility[b];
    });
  }
}

void Map::UpdatePointAppearance(MapPoint* point, const OrbExtractor& orb) {
  if (point->bad || point->observations.empty()) return;
  std::vector<const uint8_t*> descriptors;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (auto& [keyframe, index] : point->observations) {
    descriptors.push_back(keyframe->features.descriptors.ptr<uint8_t>(index));
    normal += (point->position_world - keyframe->CentreWorld()).normalized();
  }
  // The descriptor with the least median distance to the others (ORB-SLAM's choice).
  size_t best = 0;
  int best_median = 1 << 30;
  for (size_t i = 0; i < descriptors.size(); ++i) {
    std::vector<int> d;
    for (size_t j = 0; j < descriptors.size(); ++j)
      if (j != i) d.push_back(DescriptorDistance(descriptors[i], descriptors[j]));
    if (d.empty()) break;
    std::nth_element(d.begin(), d.begin() + static_cast<long>((d.size() - 1) / 2), d.end());
    if (d[(d.size() - 1) / 2] < best_median) {
      best_median = d[(d.size() - 1) / 2];
      best = i;
    }
  }
  std::copy_n(descriptors[best], point->descriptor.size(), point->descriptor.begin());
  point->normal = normal.normalized();
  KeyFrame* reference = point->reference != nullptr && !point->reference->bad &&
                                point->observations.count(point->reference)
                            ? point->reference
                            : point->observations.begin()->first;
  const int level = reference->features.levels[static_cast<size_t>(point->observations[reference])];
  const double distance = (point->position_world - reference->CentreWorld()).norm();
  point->max_distance_m = distance * orb.scale(level);
  point->min_distance_m = point->max_distance_m / orb.scale(orb.levels() - 1);
}

std::vector<MapPoint*> PointsSeenBy(const std::vector<KeyFrame*>& keyframes) {
  std::set<MapPoint*, ById> seen;
  std::vector<MapPoint*> points;
  for (const KeyFrame* kf : keyframes)
    for (MapPoint* p : kf->points)
      if (p != nullptr && !p->bad && seen.insert(p).second) points.push_back(p);
  return points;
}

Eigen::Isometry3d TransformCamFromWorld(const Eigen::Isometry3d& cam_from_world_old,
                                        const Similarity3& world_new_from_old) {
  // x_cam = R x_old + t and x_old = (R_s^T (x_new - t_s)) / s, so the camera's rotation
  // becomes R R_s^T and its translation s t - R R_s^T t_s (metric in the new frame).
  const Eigen::Matrix3d rotation =
      cam_from_world_old.linear() * world_new_from_old.rotation.transpose();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotation;
  out.translation() = world_new_from_old.scale * cam_from_world_old.translation() -
                      rotation * world_new_from_old.translation;
  return out;
}

void Map::Transform(const Similarity3& world_new_from_old) {
  for (auto& [id, point] : points_)
    point->position_world = world_new_from_old * point->position_world;
  for (auto& [id, point] : points_) {
    point->min_distance_m *= world_new_from_old.scale;
    point->max_distance_m *= world_new_from_old.scale;
    point->normal = world_new_from_old.rotation * point->normal;
  }
  for (auto& [id, keyframe] : keyframes_) {
    keyframe->cam_from_world = TransformCamFromWorld(keyframe->cam_from_world, world_new_from_old);
    keyframe->cam_from_parent.translation() *= world_new_from_old.scale;
  }
  transforms_.push_back(world_new_from_old);
  ++generation_;
}

std::vector<KeyFrame*> Map::KeyFrames() const {
  std::vector<KeyFrame*> out;
  for (auto& [id, keyframe] : keyframes_)
    if (!keyframe->bad) out.push_back(keyframe.get());
  std::sort(out.begin(), out.end(), [](KeyFrame* a, KeyFrame* b) { return a->id < b->id; });
  return out;
}

void Map::ForEachCulledKeyFrame(const std::function<void(KeyFrame&)>& visit) {
  for (auto& [id, keyframe] : keyframes_)
    if (keyframe->bad) visit(*keyframe);
}

std::vector<MapPoint*> Map::Points() const {
  std::vector<MapPoint*> out;
  for (auto& [id, point] : points_)
    if (!point->bad) out.push_back(point.get());
  std::sort(out.begin(), out.end(), [](MapPoint* a, MapPoint* b) { return a->id < b->id; });
  return out;
}

MapCounters Map::Counters() const {
  MapCounters c;
  for (auto& [id, keyframe] : keyframes_) c.keyframes += keyframe->bad ? 0 : 1;
  for (auto& [id, point] : points_) c.points += point->bad ? 0 : 1;
  return c;
}

}  // namespace amaius::slam
