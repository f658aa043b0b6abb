// The profile's camera for the renderer: a pinhole canvas large enough for the distorted view,
// and the remap that applies the plumb-bob distortion exactly as cv::projectPoints does.
#pragma once

#include <opencv2/core.hpp>

#include "core/camera_profile.h"
#include "sim/rasterizer.h"

namespace amaius {

class DistortedCamera {
 public:
  explicit DistortedCamera(const CameraProfile& profile);

  // Where to render: same focal lengths, widened to cover every distorted pixel.
  const PinholeCanvas& canvas() const { return canvas_; }
  bool distorted() const { return distorted_; }

  // The canvas position sampled for a pixel of the distorted image (bilinear in the map).
  cv::Point2d CanvasPointOf(const cv::Point2d& pixel) const;

  // Canvas render -> the profile's image (bilinear for colour, nearest for depth).
  void Distort(const cv::Mat& canvas_bgr, cv::Mat& bgr) const;
  void DistortDepth(const cv::Mat& canvas_depth, cv::Mat& depth) const;

 private:
  PinholeCanvas canvas_;
  bool distorted_ = false;
  cv::Mat map_fixed_, map_fraction_;  // cv::remap maps in fixed point
  cv::Mat map_x_, map_y_;             // float maps, for depth
};

}  // namespace amaius
