// Detector accuracy against labelled images: greedy same-class matching at an IoU threshold,
// precision and recall per class.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/detection.h"
#include "core/labelled_boxes.h"

namespace amaius {

struct ClassScore {
  std::string class_name;
  int true_positives = 0;
  int false_positives = 0;
  int missed = 0;
  double precision() const;
  double recall() const;
};

struct DetectionScores {
  std::vector<ClassScore> per_class;  // classes with ground truth or detections, by name
  ClassScore total;                   // summed over per_class
};

double IoU(const cv::Rect2f& a, const cv::Rect2f& b);

// Scores only detections and boxes whose class is in classes. Each detection, best first,
// claims the unclaimed ground-truth box of its class and image with the highest IoU, a true
// positive when that IoU reaches iou_threshold.
DetectionScores ScoreDetections(const std::map<std::string, std::vector<Detection>>& by_image,
                                const std::vector<GroundTruthBox>& truth,
                                const std::set<std::string>& classes, double iou_threshold = 0.5);

}  // namespace amaius
