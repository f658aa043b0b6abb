// A camera drifting over still photographs: a slow pan and zoom across each image, so that a
// handful of photos becomes a video with motion for the detector and the decoder.
#pragma once

#include <opencv2/core.hpp>

namespace amaius {

// The view of still at phase 0..1 of its time on screen, resized to out (letterboxed black
// bars keep the photo's aspect ratio).
cv::Mat StillFlyoverFrame(const cv::Mat& still, double phase, cv::Size out);

}  // namespace amaius
