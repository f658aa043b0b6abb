// An oracle detector: the ground-truth objects in view as detection boxes, with the errors a
// real detector makes (jitter, misses, false positives, class confusions), so that mapping can
// be evaluated apart from the detector.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "core/detection.h"
#include "sim/object_visibility.h"
#include "sim/scene.h"

namespace amaius {

struct OracleOptions {
  double min_visible_fraction = 0.3;  // less visible objects are not reported
  double max_distance_m = 8.0;
  double miss_probability = 0.3;
  double false_positives_per_frame = 0.05;
  double confusion_probability = 0.05;  // reported as another obstacle class
  double box_jitter = 0.05;             // standard deviation, relative to the box size
};

class OracleDetector {
 public:
  OracleDetector(const OracleOptions& options, uint64_t seed) : options_(options), rng_(seed) {}

  // Objects without a COCO class (a waste bin) are never reported: YOLO cannot name them.
  std::vector<Detection> Detect(const Scene& scene, const std::vector<ObjectView>& views,
                                int64_t frame_index, Timestamp t, cv::Size image_size);

 private:
  OracleOptions options_;
  std::mt19937_64 rng_;
};

}  // namespace amaius
