#include "detect/detection_metrics.h"

#include <fmt/format.h>

#include <algorithm>

namespace amaius {

double ClassScore::precision() const {
  const int detected = true_positives + false_positives;
  return detected == 0 ? 0.0 : static_cast<double>(true_positives) / detected;
}

double ClassScore::recall() const {
  const int present = true_positives + missed;
  return present == 0 ? 0.0 : static_cast<double>(true_positives) / present;
}

double IoU(const cv::Rect2f& a, const cv::Rect2f& b) {
  const double overlap = (a & b).area();
  const double together = a.area() + b.area() - overlap;
  return together <= 0 ? 0.0 : overlap / together;
}

DetectionScores ScoreDetections(const std::map<std::string, std::vector<Detection>>& by_image,
                                const std::vector<GroundTruthBox>& truth,
                                const std::set<std::string>& classes, double iou_threshold) {
  std::map<std::string, ClassScore> scores;
  std::map<std::string, std::vector<const GroundTruthBox*>> truth_by_image;
  for (const GroundTruthBox& box : truth) {
    if (classes.count(box.class_name) == 0) continue;
    truth_by_image[box.image].push_back(&box);
  }
  std::set<std::string> images;
  for (const auto& [image, detections] : by_image) images.insert(image);
  for (const auto& [image, boxes] : truth_by_image) images.insert(image);

  for (const std::string& image : images) {
    const auto truth_it = truth_by_image.find(image);
    const std::vector<const GroundTruthBox*> boxes =
        truth_it == truth_by_image.end() ? std::vector<const GroundTruthBox*>{} : truth_it->second;
    std::vector<bool> claimed(boxes.size(), false);
    std::vector<const Detection*> detections;
    if (const auto it = by_image.find(image); it != by_image.end()) {
      for (const Detection& d : it->second) {
        if (classes.count(d.class_name) != 0) detections.push_back(&d);
      }
    }
    std::stable_sort(detections.begin(), detections.end(),
                     [](const Detection* a, const Detection* b) { return a->confidence > b->confidence; });
    for (const Detection* d : detections) {
      double best_iou = 0;
      size_t best = boxes.size();
      for (size_t i = 0; i < boxes.size(); ++i) {
        if (claimed[i] || boxes[i]->class_name != d->class_name) continue;
        const double iou = IoU(d->box_px, boxes[i]->box_px);
        if (iou > best_iou) {
          best_iou = iou;
          best = i;
        }
      }
      ClassScore& score = scores[d->class_name];
      if (best < boxes.size() && best_iou >= iou_threshold) {
        claimed[best] = true;
        ++score.true_positives;
      } else {
        ++score.false_positives;
      }
    }
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (!claimed[i]) ++scores[boxes[i]->class_name].missed;
    }
  }

  DetectionScores result;
  result.total.class_name = "all";
  for (auto& [name, score] : scores) {
    score.class_name = name;
    result.total.true_positives += score.true_positives;
    result.total.false_positives += score.false_positives;
    result.total.missed += score.missed;
    result.per_class.push_back(score);
  }
  return result;
}

}  // namespace amaius
