// Draws detections onto a frame for annotated videos.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/detection.h"

namespace amaius {

void DrawDetections(const std::vector<Detection>& detections, cv::Mat& bgr);

}  // namespace amaius
