#include "slam/orb_extractor.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace amaius::slam {
namespace {

constexpr int kPatchRadius = 15;  // intensity-centroid patch, as for rBRIEF's 31 px patch
constexpr int kBorderPx = 19;     // ORB's edge threshold: room for the rotated patch

// Orientation by intensity centroid (Rosin; ORB Eq. 2-3), in degrees as cv::KeyPoint wants.
float CentroidAngleDeg(const cv::Mat& image, cv::Point2f pt, const std::vector<int>& half_width) {
  const uint8_t* centre = image.ptr<uint8_t>(cvRound(pt.y)) + cvRound(pt.x);
  const auto step = static_cast<int>(image.step1());
  int m10 = 0, m01 = 0;
  for (int u = -kPatchRadius; u <= kPatchRadius; ++u) m10 += u * centre[u];
  for (int v = 1; v <= kPatchRadius; ++v) {
    int row_sum = 0;
    const int d = half_width[static_cast<size_t>(v)];
    for (int u = -d; u <= d; ++u) {
      const int below = centre[u + v * step], above = centre[u - v * step];
      row_sum += below - above;
      m10 += u * (below + above);
    }
    m01 += v * row_sum;
  }
  float angle = cv::fastAtan2(static_cast<float>(m01), static_cast<float>(m10));
  return angle;
}

// Keeps at most `wanted` keypoints of one level spread over it: the image is cut into about
// `wanted` square cells, each keeps its strongest corner, and the rest fill up by response.
std::vector<cv::KeyPoint> Distribute(std::vector<cv::KeyPoint> candidates, cv::Size size,
                                     int wanted) {
  if (static_cast<int>(candidates.size()) <= wanted) return candidates;
  const double cell = std::sqrt(static_cast<double>(size.area()) / wanted);
  const int columns = std::max(1, static_cast<int>(std::ceil(size.width / cell)));
  const int rows = std::max(1, static_cast<int>(std::ceil(size.height / cell)));
  std::sort(candidates.begin(), candidates.end(),
            [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  std::vector<char> cell_taken(static_cast<size_t>(columns * rows), 0);
  std::vector<cv::KeyPoint> kept, rest;
  kept.reserve(static_cast<size_t>(wanted));
  for (const cv::KeyPoint& kp : candidates) {
    const int c = std::min(columns - 1, static_cast<int>(kp.pt.x / cell));
    const int r = std::min(rows - 1, static_cast<int>(kp.pt.y / cell));
    char& taken = cell_taken[static_cast<size_t>(r * columns + c)];
    if (!taken && static_cast<int>(kept.size()) < wanted) {
      taken = 1;
      kept.push_back(kp);
    } else {
      rest.push_back(kp);
    }
  }
  for (size_t i = 0; i < rest.size() && static_cast<int>(kept.size()) < wanted; ++i)
    kept.push_back(rest[i]);
  return kept;
}

}  // namespace

FeatureGrid::FeatureGrid(const std::vector<Eigen::Vector2d>& points_px,
                         const Eigen::Vector2d& min_px, const Eigen::Vector2d& max_px,
                         double cell_px)
    : min_(min_px), max_(max_px), cell_px_(cell_px) {
  columns_ = std::max(1, static_cast<int>(std::ceil((max_.x() - min_.x()) / cell_px_)));
  rows_ = std::max(1, static_cast<int>(std::ceil((max_.y() - min_.y()) / cell_px_)));
  // Counting sort by cell: cell k holds indices_[cell_start_[k], cell_start_[k + 1]).
  std::vector<int> cell_of(points_px.size(), -1);
  cell_start_.assign(static_cast<size_t>(columns_ * rows_) + 1, 0);
  for (size_t i = 0; i < points_px.size(); ++i) {
    if (!Contains(points_px[i])) continue;
    const int c = static_cast<int>((points_px[i].x() - min_.x()) / cell_px_);
    const int r = static_cast<int>((points_px[i].y() - min_.y()) / cell_px_);
    cell_of[i] = r * columns_ + c;
    ++cell_start_[static_cast<size_t>(cell_of[i]) + 1];
  }
  for (size_t k = 1; k < cell_start_.size(); ++k) cell_start_[k] += cell_start_[k - 1];
  indices_.resize(static_cast<size_t>(cell_start_.back()));
  std::vector<int> next(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t i = 0; i < points_px.size(); ++i)
    if (cell_of[i] >= 0)
      indices_[static_cast<size_t>(next[static_cast<size_t>(cell_of[i])]++)] = static_cast<int>(i);
}

void FeatureGrid::Query(const std::vector<Eigen::Vector2d>& points_px,
                        const std::vector<int8_t>& levels, const Eigen::Vector2d& centre_px,
                        double radius_px, int min_level, int max_level,
                        std::vector<int>& out) const {
  if (cell_start_.empty()) return;
  const int c0 =
      std::max(0, static_cast<int>(std::floor((centre_px.x() - radius_px - min_.x()) / cell_px_)));
  const int c1 =
      std::min(columns_ - 1,
               static_cast<int>(std::floor((centre_px.x() + radius_px - min_.x()) / cell_px_)));
  const int r0 =
      std::max(0, static_cast<int>(std::floor((centre_px.y() - radius_px - min_.y()) / cell_px_)));
  const int r1 = std::min(
      rows_ - 1, static_cast<int>(std::floor((centre_px.y() + radius_px - min_.y()) / cell_px_)));
  const double radius2 = radius_px * radius_px;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const auto cell = static_cast<size_t>(r * columns_ + c);
      for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const int i = indices_[static_cast<size_t>(k)];
        const int level = levels[static_cast<size_t>(i)];
        if (level < min_level || (max_level >= 0 && level > max_level)) continue;
        if ((points_px[static_cast<size_t>(i)] - centre_px).squaredNorm() <= radius2)
          out.push_back(i);
      }
    }
  }
}

Undistorter::Undistorter(const CameraProfile& camera) : camera_(camera) {
  distorted_ = std::any_of(camera.distortion.begin(), camera.distortion.end(),
                           [](double d) { return d != 0; });
  std::vector<cv::Point2f> border;
  const auto w = static_cast<float>(camera.width_px), h = static_cast<float>(camera.height_px);
  for (int i = 0; i <= 10; ++i) {
    const float f = static_cast<float>(i) / 10;
    border.insert(border.end(), {{f * w, 0}, {f * w, h}, {0, f * h}, {w, f * h}});
  }
  min_px_ = Eigen::Vector2d::Constant(1e9);
  max_px_ = Eigen::Vector2d::Constant(-1e9);
  for (const Eigen::Vector2d& p : Undistort(border)) {
    min_px_ = min_px_.cwiseMin(p);
    max_px_ = max_px_.cwiseMax(p);
  }
}

std::vector<Eigen::Vector2d> Undistorter::Undistort(
    const std::vector<cv::Point2f>& distorted_px) const {
  std::vector<Eigen::Vector2d> out(distorted_px.size());
  if (!distorted_ || distorted_px.empty()) {
    for (size_t i = 0; i < distorted_px.size(); ++i)
      out[i] = {distorted_px[i].x, distorted_px[i].y};
    return out;
  }
  std::vector<cv::Point2f> undistorted;
  const cv::Matx33d K = camera_.K();
  cv::undistortPoints(distorted_px, undistorted, K, camera_.DistortionCoefficients(), cv::noArray(),
                      K);
  for (size_t i = 0; i < undistorted.size(); ++i) out[i] = {undistorted[i].x, undistorted[i].y};
  return out;
}

OrbExtractor::OrbExtractor(const OrbSettings& settings, const CameraProfile& camera)
    : settings_(settings), undistorter_(camera) {
  scales_.resize(static_cast<size_t>(settings.levels));
  for (int l = 0; l < settings.levels; ++l)
    scales_[static_cast<size_t>(l)] = std::pow(settings.scale_factor, l);
  // Features per level fall with the level's area (ORB-SLAM's geometric share).
  const double f = 1.0 / settings.scale_factor;
  double share = settings.features * (1 - f) / (1 - std::pow(f, settings.levels));
  int assigned = 0;
  for (int l = 0; l + 1 < settings.levels; ++l) {
    features_per_level_.push_back(static_cast<int>(std::lround(share)));
    assigned += features_per_level_.back();
    share *= f;
  }
  features_per_level_.push_back(std::max(0, settings.features - assigned));
  circle_half_width_.resize(kPatchRadius + 1);
  for (int v = 0; v <= kPatchRadius; ++v)
    circle_half_width_[static_cast<size_t>(v)] =
        static_cast<int>(std::floor(std::sqrt(kPatchRadius * kPatchRadius - v * v) + 0.5));
}

Features OrbExtractor::Extract(const cv::Mat& gray) const {
  // From the coarsest level down: where most cells of a level had strong corners, the next
  // finer one (much the same view) searches at the lower threshold only where it needs to.
  constexpr double kWeakCellsOnlyBelowShare = 0.5;
  std::vector<std::vector<cv::KeyPoint>> level_keypoints(static_cast<size_t>(settings_.levels));
  double coarser_weak_share = 1;
  for (int level = settings_.levels - 1; level >= 0; --level) {
    const double s = scales_[static_cast<size_t>(level)];
    cv::Mat level_image = gray;
    if (level > 0)
      cv::resize(gray, level_image,
                 cv::Size(static_cast<int>(std::lround(gray.cols / s)),
                          static_cast<int>(std::lround(gray.rows / s))),
                 0, 0, cv::INTER_LINEAR);
    if (level_image.cols <= 2 * kBorderPx + 1 || level_image.rows <= 2 * kBorderPx + 1) continue;
    const cv::Rect inner(kBorderPx, kBorderPx, level_image.cols - 2 * kBorderPx,
                         level_image.rows - 2 * kBorderPx);
    CellCorners found = FindCellCorners(level_image(inner), settings_.corners,
                                        coarser_weak_share < kWeakCellsOnlyBelowShare);
    coarser_weak_share = found.weak_share;
    for (cv::KeyPoint& kp : found.corners) kp.pt += cv::Point2f(kBorderPx, kBorderPx);
    std::vector<cv::KeyPoint> kept = Distribute(std::move(found.corners), level_image.size(),
                                                features_per_level_[static_cast<size_t>(level)]);
    for (cv::KeyPoint& kp : kept) {
      kp.angle = CentroidAngleDeg(level_image, kp.pt, circle_half_width_);
      kp.octave = level;
      kp.size = 31.0f * static_cast<float>(s);
      kp.pt *= static_cast<float>(s);
    }
    level_keypoints[static_cast<size_t>(level)] = std::move(kept);
  }
  Features features;
  std::vector<cv::KeyPoint> keypoints;
  for (const std::vector<cv::KeyPoint>& level : level_keypoints)
    keypoints.insert(keypoints.end(), level.begin(), level.end());
  // rBRIEF descriptors from OpenCV on its own blurred pyramid; the keypoints come sorted by
  // level with the orientation set, so it keeps them all in order.
  static thread_local cv::Ptr<cv::ORB> orb;
  if (!orb || orb->getNLevels() != settings_.levels ||
      orb->getScaleFactor() != settings_.scale_factor)
    orb = cv::ORB::create(settings_.features, static_cast<float>(settings_.scale_factor),
                          settings_.levels, kBorderPx);
  orb->compute(gray, keypoints, features.descriptors);
  features.distorted_px.resize(keypoints.size());
  features.levels.resize(keypoints.size());
  features.angles_deg.resize(keypoints.size());
  for (size_t i = 0; i < keypoints.size(); ++i) {
    features.distorted_px[i] = keypoints[i].pt;
    features.levels[i] = static_cast<int8_t>(keypoints[i].octave);
    features.angles_deg[i] = keypoints[i].angle;
  }
  features.points_px = undistorter_.Undistort(features.distorted_px);
  features.grid = FeatureGrid(features.points_px, undistorter_.min_px(), undistorter_.max_px(), 32);
  return features;
}

int DescriptorDistance(const uint8_t* a, const uint8_t* b) {
  int distance = 0;
  for (int i = 0; i < 32; i += 8) {
    uint64_t x, y;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    distance += std::popcount(x ^ y);
  }
  return distance;
}

}  // namespace amaius::slam
