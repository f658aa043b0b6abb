// ORB features on an image pyramid, spread over the image by a grid per level (as ORB-SLAM
// does with its quadtree), with undistorted coordinates for geometry and a grid for windowed
// search.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera_profile.h"
#include "slam/cell_corners.h"

namespace amaius::slam {

struct OrbSettings {
  int features = 1500;
  int levels = 8;
  double scale_factor = 1.2;
  CellCornerSettings corners;  // FAST per cell
  bool operator==(const OrbSettings&) const = default;
};

// Keypoints of one image in cells of the undistorted image, for radius queries.
class FeatureGrid {
 public:
  FeatureGrid() = default;
  FeatureGrid(const std::vector<Eigen::Vector2d>& points_px, const Eigen::Vector2d& min_px,
              const Eigen::Vector2d& max_px, double cell_px);
  // Indices of the points within radius_px of centre whose level is in [min_level, max_level]
  // (a negative max_level: no limit), appended to out.
  void Query(const std::vector<Eigen::Vector2d>& points_px, const std::vector<int8_t>& levels,
             const Eigen::Vector2d& centre_px, double radius_px, int min_level, int max_level,
             std::vector<int>& out) const;
  bool Contains(const Eigen::Vector2d& p_px) const {
    return p_px.x() >= min_.x() && p_px.y() >= min_.y() && p_px.x() < max_.x() &&
           p_px.y() < max_.y();
  }

 private:
  Eigen::Vector2d min_ = Eigen::Vector2d::Zero(), max_ = Eigen::Vector2d::Zero();
  double cell_px_ = 1;
  int columns_ = 0, rows_ = 0;
  std::vector<int> cell_start_;  // per cell, then the end
  std::vector<int> indices_;     // point indices, cell by cell
};

struct Features {
  std::vector<cv::Point2f> distorted_px;   // as the camera saw them, at level 0 (frames only)
  std::vector<Eigen::Vector2d> points_px;  // undistorted pixel coordinates
  std::vector<int8_t> levels;
  std::vector<float> angles_deg;  // orientation
  cv::Mat descriptors;            // N x 32 bytes
  FeatureGrid grid;
  size_t size() const { return points_px.size(); }
};

// The undistorted pixel coordinates of distorted pixels.
class Undistorter {
 public:
  explicit Undistorter(const CameraProfile& camera);
  std::vector<Eigen::Vector2d> Undistort(const std::vector<cv::Point2f>& distorted_px) const;
  // Bounds of the undistorted image (from its border).
  Eigen::Vector2d min_px() const { return min_px_; }
  Eigen::Vector2d max_px() const { return max_px_; }

 private:
  CameraProfile camera_;
  bool distorted_ = false;
  Eigen::Vector2d min_px_, max_px_;
};

class OrbExtractor {
 public:
  OrbExtractor(const OrbSettings& settings, const CameraProfile& camera);
  Features Extract(const cv::Mat& gray) const;

  int levels() const { return settings_.levels; }
  double scale(int level) const { return scales_[static_cast<size_t>(level)]; }
  // Variance of a keypoint's position at a level, in level-0 pixels squared.
  double sigma2(int level) const {
    return scales_[static_cast<size_t>(level)] * scales_[static_cast<size_t>(level)];
  }
  double scale_factor() const { return settings_.scale_factor; }
  const Undistorter& undistorter() const { return undistorter_; }

 private:
  OrbSettings settings_;
  Undistorter undistorter_;
  std::vector<double> scales_;
  std::vector<int> features_per_level_;
  std::vector<int> circle_half_width_;  // intensity-centroid patch: half width per row
};

// Hamming distance of two 32-byte descriptors.
int DescriptorDistance(const uint8_t* a, const uint8_t* b);
inline int DescriptorDistance(const cv::Mat& a, int row_a, const cv::Mat& b, int row_b) {
  return DescriptorDistance(a.ptr<uint8_t>(row_a), b.ptr<uint8_t>(row_b));
}

}  // namespace amaius::slam
