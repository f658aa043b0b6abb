#include "sim/still_flyover.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace amaius {

cv::Mat StillFlyoverFrame(const cv::Mat& still, double phase, cv::Size out) {
  phase = std::clamp(phase, 0.0, 1.0);
  // Zoom from the whole photo to 85 % of it while drifting right and down by 7.5 %.
  const double zoom = 1.0 - 0.15 * phase;
  const cv::Size2d window(still.cols * zoom, still.rows * zoom);
  const cv::Point2d corner((still.cols - window.width) * phase, (still.rows - window.height) * phase);
  // The affine map from the window to the output, fitted inside it.
  const double scale = std::min(out.width / window.width, out.height / window.height);
  const cv::Point2d margin((out.width - window.width * scale) / 2,
                           (out.height - window.height * scale) / 2);
  const cv::Matx23d out_from_still(scale, 0, margin.x - corner.x * scale, 0, scale,
                                   margin.y - corner.y * scale);
  cv::Mat frame;
  cv::warpAffine(still, frame, out_from_still, out, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return frame;
}

}  // namespace amaius
