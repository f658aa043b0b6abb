// What a small drone's camera does to an image: vignetting, exposure that drifts, motion blur
// from the camera's own motion, and sensor noise.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "core/settings.h"

namespace amaius {

// Defaults and meanings: SimSettings (config/amaius.yaml, sim section).
struct ImageEffectsOptions {
  double noise_sigma = SimSettings{}.image_noise_sigma;  // grey levels of Gaussian sensor noise
  double vignetting = SimSettings{}.vignetting;          // brightness lost in the corners
  double exposure_swing = SimSettings{}.exposure_swing;  // +- relative gain, drifting slowly
  double motion_blur_scale = SimSettings{}.motion_blur;  // 0 disables blur

  static ImageEffectsOptions From(const SimSettings& sim) {
    return {sim.image_noise_sigma, sim.vignetting, sim.exposure_swing, sim.motion_blur};
  }
};

class ImageEffects {
 public:
  ImageEffects(cv::Size size, const ImageEffectsOptions& options, uint64_t seed);

  // blur_px: image motion during the exposure (pixels, x and y). t_s drives the exposure drift.
  void Apply(double t_s, const cv::Point2d& blur_px, cv::Mat& bgr);

 private:
  ImageEffectsOptions options_;
  cv::Mat gain_;  // CV_32FC3 vignetting mask
  cv::RNG rng_;
  cv::Mat noise_;
  double phase_;
};

}  // namespace amaius
