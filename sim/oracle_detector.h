// An oracle detector: the ground-truth objects in view as detection boxes, with the errors a
// real detector makes (jitter, misses, false positives, class confusions), so that mapping can
// be evaluated apart from the detector.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "core/detection.h"
#include "core/settings.h"
#include "sim/object_visibility.h"
#include "sim/scene.h"

namespace amaius {

// Defaults and meanings: SimSettings (config/amaius.yaml, sim.oracle_*).
struct OracleOptions {
  double min_visible_fraction = SimSettings{}.oracle_min_visible_fraction;
  double max_distance_m = SimSettings{}.oracle_max_distance_m;
  double miss_probability = SimSettings{}.oracle_miss_probability;
  double false_positives_per_frame = SimSettings{}.oracle_false_positives_per_frame;
  double confusion_probability = SimSettings{}.oracle_confusion_probability;  // another obstacle class
  double box_jitter = SimSettings{}.oracle_box_jitter;  // standard deviation, relative to the box size

  static OracleOptions From(const SimSettings& sim) {
    return {sim.oracle_min_visible_fraction, sim.oracle_max_distance_m, sim.oracle_miss_probability,
            sim.oracle_false_positives_per_frame, sim.oracle_confusion_probability, sim.oracle_box_jitter};
  }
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
