#include "sim/distorted_camera.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace amaius {

DistortedCamera::DistortedCamera(const CameraProfile& profile) {
  const cv::Size size(profile.width_px, profile.height_px);
  canvas_ = {size, profile.fx, profile.fy, profile.cx, profile.cy};
  distorted_ = std::any_of(profile.distortion.begin(), profile.distortion.end(),
                           [](double k) { return k != 0.0; });
  if (!distorted_) return;

  // Undistorted normalised coordinates of every output pixel centre.
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<size_t>(size.area()));
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
  }
  std::vector<cv::Point2f> normalised;
  cv::undistortPoints(pixels, normalised, profile.K(), profile.DistortionCoefficients(), cv::noArray(),
                      cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
  float min_x = 1e9f, min_y = 1e9f, max_x = -1e9f, max_y = -1e9f;
  for (auto& p : normalised) {
    p = {static_cast<float>(profile.fx * p.x), static_cast<float>(profile.fy * p.y)};
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  }
  // The canvas covers them with a margin of 2 pixels for bilinear sampling.
  const double cx = -std::floor(min_x) + 2, cy = -std::floor(min_y) + 2;
  canvas_.cx = cx;
  canvas_.cy = cy;
  canvas_.size = cv::Size(static_cast<int>(std::ceil(max_x + cx)) + 3,
                          static_cast<int>(std::ceil(max_y + cy)) + 3);
  map_x_.create(size, CV_32F);
  map_y_.create(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const cv::Point2f& p = normalised[static_cast<size_t>(y * size.width + x)];
      map_x_.at<float>(y, x) = static_cast<float>(p.x + cx);
      map_y_.at<float>(y, x) = static_cast<float>(p.y + cy);
    }
  }
  cv::convertMaps(map_x_, map_y_, map_fixed_, map_fraction_, CV_16SC2);
}

cv::Point2d DistortedCamera::CanvasPointOf(const cv::Point2d& pixel) const {
  if (!distorted_) return pixel;
  cv::Mat patch_x, patch_y;
  cv::getRectSubPix(map_x_, cv::Size(1, 1), cv::Point2f(pixel), patch_x);
  cv::getRectSubPix(map_y_, cv::Size(1, 1), cv::Point2f(pixel), patch_y);
  return {patch_x.at<float>(0), patch_y.at<float>(0)};
}

void DistortedCamera::Distort(const cv::Mat& canvas_bgr, cv::Mat& bgr) const {
  if (!distorted_) {
    canvas_bgr.copyTo(bgr);
    return;
  }
  cv::remap(canvas_bgr, bgr, map_fixed_, map_fraction_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

void DistortedCamera::DistortDepth(const cv::Mat& canvas_depth, cv::Mat& depth) const {
  if (!distorted_) {
    canvas_depth.copyTo(depth);
    return;
  }
  cv::remap(canvas_depth, depth, map_x_, map_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT);
}

}  // namespace amaius
