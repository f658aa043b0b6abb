// One 2D object detection in one frame.
#pragma once

#include <cstdint>
#include <opencv2/core/types.hpp>
#include <string>

#include "core/time.h"

namespace amaius {

struct Detection {
  int64_t frame_index = 0;
  Timestamp t{0};
  int class_id = 0;        // COCO index (0..79, Darknet order)
  std::string class_name;  // COCO name, e.g. "chair"
  float confidence = 0.f;  // objectness times class probability
  cv::Rect2f box_px;       // x, y of the top-left corner, width, height, in pixels
};

}  // namespace amaius
