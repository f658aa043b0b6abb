#include "sim/image_effects.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace amaius {

ImageEffects::ImageEffects(cv::Size size, const ImageEffectsOptions& options, uint64_t seed)
    : options_(options), rng_(seed), phase_(static_cast<double>(seed % 1000) * 0.37) {
  cv::Mat gain(size, CV_32F);
  const double cx = size.width / 2.0, cy = size.height / 2.0;
  const double corner = std::hypot(cx, cy);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const double r = std::hypot(x - cx, y - cy) / corner;
      gain.at<float>(y, x) = static_cast<float>(1.0 - options.vignetting * r * r);
    }
  }
  cv::merge(std::vector<cv::Mat>{gain, gain, gain}, gain_);
}

void ImageEffects::Apply(double t_s, const cv::Point2d& blur_px, cv::Mat& bgr) {
  const cv::Point2d blur = blur_px * options_.motion_blur_scale;
  const double length = std::hypot(blur.x, blur.y);
  if (length >= 1.5) {
    const int size = static_cast<int>(std::ceil(length)) | 1;
    cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
    const cv::Point2d centre(size / 2, size / 2);
    cv::line(kernel, centre - blur * 0.5, centre + blur * 0.5, cv::Scalar(1.0), 1, cv::LINE_AA);
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(bgr, bgr, -1, kernel);
  }
  const double exposure = 1.0 + options_.exposure_swing * std::sin(0.4 * t_s + phase_) *
                                    std::cos(0.13 * t_s + 2 * phase_);
  cv::Mat image;
  bgr.convertTo(image, CV_32FC3, exposure);
  cv::multiply(image, gain_, image);
  if (options_.noise_sigma > 0) {
    noise_.create(image.size(), CV_32FC3);
    rng_.fill(noise_, cv::RNG::NORMAL, 0.0, options_.noise_sigma);
    image += noise_;
  }
  image.convertTo(bgr, CV_8UC3);
}

}  // namespace amaius
