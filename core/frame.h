// A decoded video frame as it travels from the decoder to SLAM and the detector.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "core/time.h"

namespace amaius {

struct Frame {
  int64_t index = 0;     // 0-based position in the decoded stream
  Timestamp t{0};        // arrival time of the frame's first byte
  cv::Mat gray;          // CV_8UC1, empty when not requested
  cv::Mat bgr;           // CV_8UC3, empty when not requested
  bool corrupt = false;  // the decoder concealed errors in this frame
};

}  // namespace amaius
