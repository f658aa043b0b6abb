#include "slam/matcher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <optional>

namespace amaius::slam {
namespace {

// Rotation consistency (ORB-SLAM): the keypoint orientation changes between matches fall in a
// 30-bin histogram; matches outside the three dominant bins are rejected.
class RotationHistogram {
 public:
  void Add(int match, float angle1_deg, float angle2_deg) {
    float diff = angle1_deg - angle2_deg;
    if (diff < 0) diff += 360;
    auto bin = static_cast<size_t>(std::lround(diff / (360.0f / kBins)));
    if (bin == kBins) bin = 0;
    bins_[bin].push_back(match);
  }
  // The matches outside the dominant bins.
  std::vector<int> Rejected() const {
    std::array<size_t, kBins> order{};
    for (size_t i = 0; i < kBins; ++i) order[i] = i;
    std::partial_sort(order.begin(), order.begin() + 3, order.end(),
                      [&](size_t a, size_t b) { return bins_[a].size() > bins_[b].size(); });
    const size_t max = bins_[order[0]].size();
    std::array<bool, kBins> keep{};
    keep[order[0]] = true;
    for (size_t k = 1; k < 3; ++k) keep[order[k]] = bins_[order[k]].size() >= max / 10;
    std::vector<int> rejected;
    for (size_t i = 0; i < kBins; ++i)
      if (!keep[i]) rejected.insert(rejected.end(), bins_[i].begin(), bins_[i].end());
    return rejected;
  }

 private:
  static constexpr size_t kBins = 30;
  std::array<std::vector<int>, kBins> bins_;
};

struct Best {
  int distance = 256, second = 256, index = -1, level = -1, second_level = -1;
  void Offer(int d, int i, int lvl) {
    if (d < distance) {
      second = distance;
      second_level = level;
      distance = d;
      index = i;
      level = lvl;
    } else if (d < second) {
      second = d;
      second_level = lvl;
    }
  }
};

// Where a camera would see a map point: in front, inside the image, within the point's scale
// range and no more than 60 deg off its mean viewing direction.
struct PointView {
  Eigen::Vector2d px;
  double view_cos;
  int level;  // predicted pyramid level
};

std::optional<PointView> ViewOf(const MatchContext& context, const MapPoint& point,
                                const Eigen::Isometry3d& cam_from_world,
                                const Eigen::Vector3d& centre_world) {
  const Eigen::Vector3d p_cam = cam_from_world * point.position_world;
  if (p_cam.z() <= 0) return std::nullopt;
  const Eigen::Vector2d px = context.camera.Project(p_cam);
  if (!context.camera.InImage(px)) return std::nullopt;
  const Eigen::Vector3d ray = point.position_world - centre_world;
  const double distance = ray.norm();
  if (distance < 0.8 * point.min_distance_m || distance > 1.2 * point.max_distance_m)
    return std::nullopt;
  const double view_cos = ray.dot(point.normal) / distance;
  if (view_cos < 0.5) return std::nullopt;
  return PointView{px, view_cos, point.PredictLevel(distance, context.orb)};
}

// The radius factor ORB-SLAM gives by viewing angle: wider for oblique views.
double ViewRadius(double view_cos) { return view_cos > 0.998 ? 2.5 : 4.0; }

}  // namespace

int SearchForInitialisation(const MatchContext& context, const Features& first,
                            const Features& second, std::vector<Eigen::Vector2d>& predicted_px,
                            std::vector<int>& matches, double window_px) {
  matches.assign(first.size(), -1);
  std::vector<int> distance_of_second(second.size(), 256), match_of_second(second.size(), -1);
  RotationHistogram histogram;
  std::vector<int> candidates;
  int count = 0;
  for (size_t i = 0; i < first.size(); ++i) {
    const int level = first.levels[i];
    candidates.clear();
    second.grid.Query(second.points_px, second.levels, predicted_px[i],
                      window_px * context.orb.scale(level), level, level, candidates);
    Best best;
    for (int j : candidates)
      best.Offer(DescriptorDistance(first.descriptors, static_cast<int>(i), second.descriptors, j),
                 j, level);
    if (best.distance > kHammingLow || best.distance >= 0.9 * best.second) continue;
    const auto j = static_cast<size_t>(best.index);
    if (match_of_second[j] >= 0) {  // keep the closer of two claims on one keypoint
      if (distance_of_second[j] <= best.distance) continue;
      matches[static_cast<size_t>(match_of_second[j])] = -1;
      --count;
    }
    matches[i] = best.index;
    match_of_second[j] = static_cast<int>(i);
    distance_of_second[j] = best.distance;
    ++count;
  }
  for (size_t i = 0; i < first.size(); ++i)
    if (matches[i] >= 0)
      histogram.Add(static_cast<int>(i), first.angles_deg[i],
                    second.angles_deg[static_cast<size_t>(matches[i])]);
  for (int i : histogram.Rejected()) {
    if (matches[static_cast<size_t>(i)] >= 0) {
      matches[static_cast<size_t>(i)] = -1;
      --count;
    }
  }
  for (size_t i = 0; i < first.size(); ++i)
    if (matches[i] >= 0) predicted_px[i] = second.points_px[static_cast<size_t>(matches[i])];
  return count;
}

int SearchByProjection(const MatchContext& context, TrackingFrame& frame, const TrackingFrame& last,
                       double radius_px) {
  RotationHistogram histogram;
  std::vector<int> candidates;
  int count = 0;
  for (size_t i = 0; i < last.points.size(); ++i) {
    MapPoint* point = last.points[i];
    if (point == nullptr || last.outlier[i] || point->bad) continue;
    const Eigen::Vector3d p_cam = frame.cam_from_world * point->position_world;
    if (p_cam.z() <= 0) continue;
    const Eigen::Vector2d px = context.camera.Project(p_cam);
    if (!context.camera.InImage(px)) continue;
    const int level = last.features.levels[i];
    candidates.clear();
    frame.features.grid.Query(frame.features.points_px, frame.features.levels, px,
                              radius_px * context.orb.scale(level), std::max(0, level - 1),
                              level + 1, candidates);
    Best best;
    for (int j : candidates) {
      MapPoint* existing = frame.points[static_cast<size_t>(j)];
      if (existing != nullptr && !existing->observations.empty()) continue;
      best.Offer(
          DescriptorDistance(point->descriptor.data(), frame.features.descriptors.ptr<uint8_t>(j)),
          j, 0);
    }
    if (best.distance > kHammingHigh) continue;
    frame.points[static_cast<size_t>(best.index)] = point;
    frame.outlier[static_cast<size_t>(best.index)] = 0;
    histogram.Add(best.index, last.features.angles_deg[i],
                  frame.features.angles_deg[static_cast<size_t>(best.index)]);
    ++count;
  }
  for (int j : histogram.Rejected()) {
    frame.points[static_cast<size_t>(j)] = nullptr;
    --count;
  }
  return count;
}

int SearchByProjection(const MatchContext& context, TrackingFrame& frame,
                       const std::vector<MapPoint*>& points, double radius_factor) {
  const Eigen::Vector3d centre = frame.cam_from_world.inverse().translation();
  std::vector<int> candidates;
  int count = 0;
  for (MapPoint* point : points) {
    if (point->bad) continue;
    const auto view = ViewOf(context, *point, frame.cam_from_world, centre);
    if (!view) continue;
    ++point->visible;
    candidates.clear();
    frame.features.grid.Query(
        frame.features.points_px, frame.features.levels, view->px,
        radius_factor * ViewRadius(view->view_cos) * context.orb.scale(view->level),
        std::max(0, view->level - 1), view->level, candidates);
    Best best;
    for (int j : candidates) {
      MapPoint* existing = frame.points[static_cast<size_t>(j)];
      if (existing != nullptr && !existing->observations.empty()) continue;
      best.Offer(
          DescriptorDistance(point->descriptor.data(), frame.features.descriptors.ptr<uint8_t>(j)),
          j, frame.features.levels[static_cast<size_t>(j)]);
    }
    if (best.distance > kHammingHigh) continue;
    if (best.level == best.second_level && best.distance > 0.8 * best.second) continue;
    frame.points[static_cast<size_t>(best.index)] = point;
    frame.outlier[static_cast<size_t>(best.index)] = 0;
    ++count;
  }
  return count;
}

int SearchByDescriptors(const KeyFrame& keyframe, TrackingFrame& frame, double ratio) {
  std::vector<int> rows;
  for (size_t i = 0; i < keyframe.points.size(); ++i)
    if (keyframe.points[i] != nullptr && !keyframe.points[i]->bad)
      rows.push_back(static_cast<int>(i));
  if (rows.empty() || frame.features.size() < 2) return 0;
  cv::Mat query(static_cast<int>(rows.size()), 32, CV_8U);
  for (size_t r = 0; r < rows.size(); ++r)
    keyframe.features.descriptors.row(rows[r]).copyTo(query.row(static_cast<int>(r)));
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(query, frame.features.descriptors, knn, 2);
  RotationHistogram histogram;
  std::vector<int> best_distance(frame.features.size(), 256);
  int count = 0;
  for (const auto& pair : knn) {
    if (pair.size() < 2 || pair[0].distance > kHammingLow ||
        pair[0].distance > ratio * pair[1].distance)
      continue;
    const auto j = static_cast<size_t>(pair[0].trainIdx);
    const auto i = static_cast<size_t>(rows[static_cast<size_t>(pair[0].queryIdx)]);
    if (frame.points[j] != nullptr && best_distance[j] <= pair[0].distance) continue;
    if (frame.points[j] == nullptr) ++count;
    frame.points[j] = keyframe.points[i];
    frame.outlier[j] = 0;
    best_distance[j] = static_cast<int>(pair[0].distance);
    histogram.Add(static_cast<int>(j), keyframe.features.angles_deg[i],
                  frame.features.angles_deg[j]);
  }
  for (int j : histogram.Rejected()) {
    if (frame.points[static_cast<size_t>(j)] == nullptr) continue;
    frame.points[static_cast<size_t>(j)] = nullptr;
    --count;
  }
  return count;
}

std::vector<std::pair<int, int>> SearchForTriangulation(const MatchContext& context,
                                                        const KeyFrame& kf1, const KeyFrame& kf2,
                                                        const Eigen::Matrix3d& F21) {
  // The epipole of camera 1 in image 2: matches next to it carry no depth.
  const Eigen::Vector3d centre1_in_2 = kf2.cam_from_world * kf1.CentreWorld();
  const Eigen::Vector2d epipole = context.camera.Project(centre1_in_2);
  const bool epipole_valid = centre1_in_2.z() > 0;
  // The Hamming distance of every pair of free keypoints, then the epipolar test only for
  // descriptor-close pairs. (cv::batchDistance spent more in OpenCV's per-call tracing and
  // thread pool than in the distances.)
  std::vector<int> free1, free2;
  for (size_t i = 0; i < kf1.points.size(); ++i)
    if (kf1.points[i] == nullptr) free1.push_back(static_cast<int>(i));
  for (size_t j = 0; j < kf2.points.size(); ++j)
    if (kf2.points[j] == nullptr) free2.push_back(static_cast<int>(j));
  if (free1.empty() || free2.empty()) return {};
  std::vector<const uint8_t*> descriptors2;
  for (int j : free2) descriptors2.push_back(kf2.features.descriptors.ptr<uint8_t>(j));
  std::vector<int> best_of_second(kf2.points.size(), -1),
      best_distance_of_second(kf2.points.size(), 256);
  std::vector<int> match_of_first(kf1.points.size(), -1);
  for (size_t r = 0; r < free1.size(); ++r) {
    const auto i = static_cast<size_t>(free1[r]);
    const Eigen::Vector2d& x1 = kf1.features.points_px[i];
    const Eigen::Vector3d line = F21 * x1.homogeneous();
    const double line_norm2 = line.x() * line.x() + line.y() * line.y();
    if (line_norm2 <= 0) continue;
    const uint8_t* descriptor1 = kf1.features.descriptors.ptr<uint8_t>(free1[r]);
    int best = -1, best_d = kHammingLow + 1;
    for (size_t c = 0; c < free2.size(); ++c) {
      const int d = DescriptorDistance(descriptor1, descriptors2[c]);
      if (d >= best_d) continue;
      const auto uj = static_cast<size_t>(free2[c]);
      const Eigen::Vector2d& x2 = kf2.features.points_px[uj];
      const double num = line.dot(x2.homogeneous());
      const int level2 = kf2.features.levels[uj];
      if (num * num / line_norm2 > 3.84 * context.orb.sigma2(level2)) continue;
      if (epipole_valid && (x2 - epipole).squaredNorm() < 100 * context.orb.sigma2(level2))
        continue;
      best_d = d;
      best = free2[c];
    }
    if (best < 0) continue;
    const auto ub = static_cast<size_t>(best);
    if (best_of_second[ub] >= 0) {
      if (best_distance_of_second[ub] <= best_d) continue;
      match_of_first[static_cast<size_t>(best_of_second[ub])] = -1;
    }
    best_of_second[ub] = static_cast<int>(i);
    best_distance_of_second[ub] = best_d;
    match_of_first[i] = best;
  }
  RotationHistogram histogram;
  for (size_t i = 0; i < match_of_first.size(); ++i)
    if (match_of_first[i] >= 0)
      histogram.Add(static_cast<int>(i), kf1.features.angles_deg[i],
                    kf2.features.angles_deg[static_cast<size_t>(match_of_first[i])]);
  for (int i : histogram.Rejected()) match_of_first[static_cast<size_t>(i)] = -1;
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < match_of_first.size(); ++i)
    if (match_of_first[i] >= 0) pairs.emplace_back(static_cast<int>(i), match_of_first[i]);
  return pairs;
}

int Fuse(const MatchContext& context, Map& map, KeyFrame& keyframe,
         const std::vector<MapPoint*>& points, double radius_factor) {
  const Eigen::Vector3d centre = keyframe.CentreWorld();
  std::vector<int> candidates;
  int fused = 0;
  for (MapPoint* point : points) {
    if (point == nullptr || point->bad || point->observations.count(&keyframe)) continue;
    const auto view = ViewOf(context, *point, keyframe.cam_from_world, centre);
    if (!view) continue;
    const Eigen::Vector2d& px = view->px;
    candidates.clear();
    keyframe.features.grid.Query(keyframe.features.points_px, keyframe.features.levels, px,
                                 radius_factor * context.orb.scale(view->level),
                                 std::max(0, view->level - 1), view->level + 1, candidates);
    int best = -1, best_d = kHammingLow + 1;
    for (int j : candidates) {
      const auto uj = static_cast<size_t>(j);
      const double error2 = (keyframe.features.points_px[uj] - px).squaredNorm();
      if (error2 > 5.99 * context.orb.sigma2(keyframe.features.levels[uj])) continue;
      const int d = DescriptorDistance(point->descriptor.data(),
                                       keyframe.features.descriptors.ptr<uint8_t>(j));
      if (d < best_d) {
        best_d = d;
        best = j;
      }
    }
    if (best < 0) continue;
    MapPoint* there = keyframe.points[static_cast<size_t>(best)];
    if (there != nullptr && !there->bad) {
      if (there->observations.size() > point->observations.size())
        map.Replace(point, there);
      else
        map.Replace(there, point);
    } else {
      map.AddObservation(point, &keyframe, best);
    }
    ++fused;
  }
  return fused;
}

}  // namespace amaius::slam
