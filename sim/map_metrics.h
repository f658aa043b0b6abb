// How good an estimated obstacle map is against ground truth.
//
// Objects: per class, Hungarian matching on centroid distance; precision, recall and F1 at
// 0.25, 0.5 and 1.0 m; for pairs matched within 1 m, 3D and top-down footprint IoU, centroid
// and size errors; duplicates (unmatched estimates within 1 m of a true object of their class)
// and phantoms (estimates farther than 1 m from every true object of their class). True objects
// of a class the detector cannot report (a waste bin for a COCO detector) are listed on their own
// rows but left out of the totals: no object map could name them.
// Passages: each true passage takes, of the estimated passages within 1 m of its walking line, the
// one that runs along it the farthest (the nearest of those that run as far); clear-width error
// and the pass / pinch / fail confusion (ADA 403.5.1 widths).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "mapping/oriented_box.h"
#include "mapping/verdict.h"
#include "sim/map_file.h"

namespace amaius {

struct ThresholdScore {
  double threshold_m = 0;
  int true_positives = 0;
  double precision = 0, recall = 0, f1 = 0;
};

struct ObjectClassMetrics {
  std::string class_name;
  bool scored = true;  // false: not a class the detector reports, so not in the totals
  int ground_truth = 0, estimated = 0;
  std::vector<ThresholdScore> scores;  // at 0.25, 0.5, 1.0 m
  int matched = 0;                     // within 1 m
  double mean_iou_3d = 0, mean_iou_footprint = 0;
  double mean_centroid_error_m = 0;
  double mean_size_error_m = 0;  // mean absolute error over the three dimensions
  int duplicates = 0, phantoms = 0;
};

struct ObjectMetrics {
  std::vector<ObjectClassMetrics> per_class;
  ObjectClassMetrics all;  // over every class
  double duplicate_rate = 0;  // duplicates / estimated
};

// detector_classes: the classes the map's detector reports; empty: every class is scored.
ObjectMetrics EvaluateObjects(const MapFile& truth, const MapFile& estimate,
                              const std::vector<std::string>& detector_classes = {});

// Top-down intersection over union of two yawed footprints, and in 3D with the z extents.
double FootprintIoU(const MapObject& a, const MapObject& b);
double BoxIoU3d(const MapObject& a, const MapObject& b);
OrientedBox BoxOf(const MapObject& object);

Verdict WidthVerdict(double clear_width_m);  // >= 0.915 pass, >= 0.815 pinch, else fail

struct PassageMatch {
  std::string name;
  double true_width_m = 0;
  bool found = false;
  double estimated_width_m = 0;
  double error_m = 0;  // estimated minus true
};

struct PassageMetrics {
  std::vector<PassageMatch> passages;
  std::array<std::array<int, 4>, 3> confusion{};  // [true verdict][estimated verdict or 3: missed]
  double mean_absolute_error_m = 0;
};

PassageMetrics EvaluatePassages(const MapFile& truth, const MapFile& estimate);

std::string FormatText(const ObjectMetrics& metrics);
std::string FormatJson(const ObjectMetrics& metrics);
std::string FormatText(const PassageMetrics& metrics);
std::string FormatJson(const PassageMetrics& metrics);

}  // namespace amaius
