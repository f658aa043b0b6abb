#include "sim/oracle_detector.h"

#include "core/coco_classes.h"

namespace amaius {

std::vector<Detection> OracleDetector::Detect(const Scene& scene, const std::vector<ObjectView>& views,
                                              int64_t frame_index, Timestamp t, cv::Size image_size) {
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> normal(0, 1);
  const auto& obstacles = DefaultObstacleClasses();
  auto make = [&](const std::string& name, const cv::Rect2f& box, float confidence) {
    Detection d;
    d.frame_index = frame_index;
    d.t = t;
    d.class_name = name;
    d.class_id = *CocoClassId(name);
    d.confidence = confidence;
    d.box_px = box;
    return d;
  };
  const cv::Rect2f image(0, 0, static_cast<float>(image_size.width), static_cast<float>(image_size.height));
  std::vector<Detection> detections;
  for (const ObjectView& view : views) {
    const std::string& name = scene.objects[static_cast<size_t>(view.object)].class_name;
    if (!CocoClassId(name) || view.visible_fraction < options_.min_visible_fraction ||
        view.distance_m > options_.max_distance_m || view.box_px.area() <= 0 ||
        unit(rng_) < options_.miss_probability) {
      continue;
    }
    const double jitter = options_.box_jitter;
    const cv::Rect2f& b = view.box_px;
    const cv::Rect2f box = cv::Rect2f(static_cast<float>(b.x + jitter * b.width * normal(rng_)),
                                      static_cast<float>(b.y + jitter * b.height * normal(rng_)),
                                      static_cast<float>(b.width * (1 + jitter * normal(rng_))),
                                      static_cast<float>(b.height * (1 + jitter * normal(rng_)))) & image;
    if (box.area() <= 0) continue;
    const bool confused = unit(rng_) < options_.confusion_probability;
    const std::string& reported = confused ? obstacles[static_cast<size_t>(unit(rng_) * obstacles.size()) % obstacles.size()] : name;
    detections.push_back(make(reported, box, static_cast<float>(0.5 + 0.5 * view.visible_fraction * unit(rng_))));
  }
  // False positives: Poisson count of random boxes of random obstacle classes.
  std::poisson_distribution<int> false_positives(options_.false_positives_per_frame);
  for (int k = false_positives(rng_); k > 0; --k) {
    const float w = static_cast<float>(image.width * (0.05 + 0.25 * unit(rng_)));
    const float h = static_cast<float>(image.height * (0.05 + 0.3 * unit(rng_)));
    const cv::Rect2f box(static_cast<float>(unit(rng_) * (image.width - w)),
                         static_cast<float>(unit(rng_) * (image.height - h)), w, h);
    detections.push_back(make(obstacles[static_cast<size_t>(unit(rng_) * obstacles.size()) % obstacles.size()], box,
                              static_cast<float>(0.25 + 0.3 * unit(rng_))));
  }
  return detections;
}

}  // namespace amaius
