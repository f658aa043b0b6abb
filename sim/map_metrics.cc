#include "sim/map_metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/hungarian.h"

namespace amaius {
namespace {

constexpr double kThresholdsM[] = {0.25, 0.5, 1.0};
constexpr double kMatchM = 1.0;
constexpr double kSameOverlapM = 0.05;  // passages' runs along a true one this close are a tie

double Distance(const MapObject& a, const MapObject& b) { return (a.centre_m - b.centre_m).norm(); }

// Mean absolute error over the three dimensions, the estimate's sides taken along the truth's:
// a box turned by 90 deg with its sides swapped is the same box.
double SizeError(const MapObject& truth, const MapObject& estimate) {
  Eigen::Vector3d size = estimate.size_m;
  if (std::abs(std::remainder(estimate.yaw_rad - truth.yaw_rad, M_PI)) > M_PI / 4)
    std::swap(size.x(), size.y());
  return (truth.size_m - size).cwiseAbs().mean();
}

// Matches estimates to truths of one class; pairs farther than limit_m do not match.
std::vector<std::pair<size_t, size_t>> Match(const std::vector<const MapObject*>& truth,
                                             const std::vector<const MapObject*>& estimate,
                                             double limit_m) {
  std::vector<std::vector<double>> cost(truth.size(), std::vector<double>(estimate.size()));
  for (size_t i = 0; i < truth.size(); ++i) {
    for (size_t j = 0; j < estimate.size(); ++j) {
      const double d = Distance(*truth[i], *estimate[j]);
      cost[i][j] = d <= limit_m ? d : 1e6;  // beyond the limit: only if nothing else is left
    }
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  const std::vector<int> assignment = AssignMinimumCost(cost);
  for (size_t i = 0; i < assignment.size(); ++i) {
    if (assignment[i] >= 0 && cost[i][static_cast<size_t>(assignment[i])] <= limit_m) {
      pairs.emplace_back(i, static_cast<size_t>(assignment[i]));
    }
  }
  return pairs;
}

void Score(ObjectClassMetrics& m, const std::vector<int>& true_positives) {
  m.scores.clear();
  for (size_t k = 0; k < std::size(kThresholdsM); ++k) {
    ThresholdScore s;
    s.threshold_m = kThresholdsM[k];
    s.true_positives = true_positives[k];
    s.precision = m.estimated ? static_cast<double>(s.true_positives) / m.estimated : 0;
    s.recall = m.ground_truth ? static_cast<double>(s.true_positives) / m.ground_truth : 0;
    s.f1 = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
    m.scores.push_back(s);
  }
}

}  // namespace

OrientedBox BoxOf(const MapObject& object) { return {object.centre_m, object.size_m, object.yaw_rad}; }

double FootprintIoU(const MapObject& a, const MapObject& b) { return FootprintIoU(BoxOf(a), BoxOf(b)); }

double BoxIoU3d(const MapObject& a, const MapObject& b) { return BoxIoU3d(BoxOf(a), BoxOf(b)); }

ObjectMetrics EvaluateObjects(const MapFile& truth, const MapFile& estimate,
                              const std::vector<std::string>& detector_classes) {
  std::set<std::string> classes;
  for (const MapObject& o : truth.objects) classes.insert(o.class_name);
  for (const MapObject& o : estimate.objects) classes.insert(o.class_name);
  ObjectMetrics metrics;
  metrics.all.class_name = "all";
  std::vector<int> all_true_positives(std::size(kThresholdsM), 0);
  double all_iou_3d = 0, all_iou_footprint = 0, all_centroid = 0, all_size = 0;
  for (const std::string& name : classes) {
    std::vector<const MapObject*> t, e;
    for (const MapObject& o : truth.objects) if (o.class_name == name) t.push_back(&o);
    for (const MapObject& o : estimate.objects) if (o.class_name == name) e.push_back(&o);
    ObjectClassMetrics m;
    m.class_name = name;
    m.scored = detector_classes.empty() ||
               std::find(detector_classes.begin(), detector_classes.end(), name) != detector_classes.end();
    m.ground_truth = static_cast<int>(t.size());
    m.estimated = static_cast<int>(e.size());
    std::vector<int> true_positives;
    for (double threshold : kThresholdsM) true_positives.push_back(static_cast<int>(Match(t, e, threshold).size()));
    Score(m, true_positives);
    const auto pairs = Match(t, e, kMatchM);
    std::vector<bool> matched(e.size(), false);
    double iou_3d = 0, iou_footprint = 0, centroid = 0, size = 0;
    for (const auto& [i, j] : pairs) {
      matched[j] = true;
      iou_3d += BoxIoU3d(*t[i], *e[j]);
      iou_footprint += FootprintIoU(*t[i], *e[j]);
      centroid += Distance(*t[i], *e[j]);
      size += SizeError(*t[i], *e[j]);
    }
    m.matched = static_cast<int>(pairs.size());
    if (m.matched > 0) {
      m.mean_iou_3d = iou_3d / m.matched;
      m.mean_iou_footprint = iou_footprint / m.matched;
      m.mean_centroid_error_m = centroid / m.matched;
      m.mean_size_error_m = size / m.matched;
    }
    for (size_t j = 0; j < e.size(); ++j) {
      if (matched[j]) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (const MapObject* o : t) nearest = std::min(nearest, Distance(*o, *e[j]));
      (nearest <= kMatchM ? m.duplicates : m.phantoms)++;
    }
    metrics.per_class.push_back(m);
    if (!m.scored) continue;
    metrics.all.ground_truth += m.ground_truth;
    metrics.all.estimated += m.estimated;
    metrics.all.matched += m.matched;
    metrics.all.duplicates += m.duplicates;
    metrics.all.phantoms += m.phantoms;
    for (size_t k = 0; k < true_positives.size(); ++k) all_true_positives[k] += true_positives[k];
    all_iou_3d += iou_3d, all_iou_footprint += iou_footprint, all_centroid += centroid, all_size += size;
  }
  Score(metrics.all, all_true_positives);
  if (metrics.all.matched > 0) {
    metrics.all.mean_iou_3d = all_iou_3d / metrics.all.matched;
    metrics.all.mean_iou_footprint = all_iou_footprint / metrics.all.matched;
    metrics.all.mean_centroid_error_m = all_centroid / metrics.all.matched;
    metrics.all.mean_size_error_m = all_size / metrics.all.matched;
  }
  metrics.duplicate_rate = metrics.all.estimated ? static_cast<double>(metrics.all.duplicates) / metrics.all.estimated : 0;
  return metrics;
}

Verdict WidthVerdict(double clear_width_m) {
  if (clear_width_m >= 0.915) return Verdict::kPass;
  if (clear_width_m >= 0.815) return Verdict::kPinch;
  return Verdict::kFail;
}

namespace {

double PointToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double s = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

// How far the estimated passage runs along the true one: the length of its projection onto the
// true walking line, within the line's ends.
double AlongOverlap(const MapPassage& estimate, const MapPassage& truth) {
  const Eigen::Vector2d line = truth.to_m - truth.from_m;
  const double length_m = line.norm();
  if (length_m == 0) return 0;
  const Eigen::Vector2d along = line / length_m;
  const double a = (estimate.from_m - truth.from_m).dot(along), b = (estimate.to_m - truth.from_m).dot(along);
  return std::max(0.0, std::min(std::max(a, b), length_m) - std::max(std::min(a, b), 0.0));
}

}  // namespace

PassageMetrics EvaluatePassages(const MapFile& truth, const MapFile& estimate) {
  PassageMetrics metrics;
  double absolute = 0;
  int found = 0;
  for (const MapPassage& t : truth.passages) {
    PassageMatch match;
    match.name = t.name;
    match.true_width_m = t.clear_width_m;
    const Eigen::Vector2d middle = 0.5 * (t.from_m + t.to_m);
    double best_overlap_m = -1, best_d = 0;
    for (const MapPassage& e : estimate.passages) {
      // The estimate must lie along the true passage: near its line and overlapping it.
      const double d = std::min(PointToSegment(middle, e.from_m, e.to_m),
                                std::min(PointToSegment(e.from_m, t.from_m, t.to_m), PointToSegment(e.to_m, t.from_m, t.to_m)));
      if (d > kMatchM) continue;
      // Of those, the one that runs along it the farthest: a stub off its side is another gap.
      const double overlap_m = AlongOverlap(e, t);
      if (overlap_m > best_overlap_m + kSameOverlapM || (overlap_m > best_overlap_m - kSameOverlapM && d < best_d)) {
        best_overlap_m = overlap_m, best_d = d;
        match.found = true;
        match.estimated_width_m = e.clear_width_m;
      }
    }
    const int true_verdict = static_cast<int>(WidthVerdict(t.clear_width_m));
    if (match.found) {
      match.error_m = match.estimated_width_m - match.true_width_m;
      absolute += std::abs(match.error_m);
      ++found;
      ++metrics.confusion[static_cast<size_t>(true_verdict)][static_cast<size_t>(WidthVerdict(match.estimated_width_m))];
    } else {
      ++metrics.confusion[static_cast<size_t>(true_verdict)][3];
    }
    metrics.passages.push_back(match);
  }
  metrics.mean_absolute_error_m = found ? absolute / found : 0;
  return metrics;
}

std::string FormatText(const ObjectMetrics& metrics) {
  std::string text = fmt::format("{:<14} {:>3} {:>3}  {:>14} {:>14} {:>14}  {:>5} {:>5} {:>6} {:>6} {:>4} {:>4}\n",
                                 "class", "gt", "est", "P/R/F1 @0.25m", "P/R/F1 @0.5m", "P/R/F1 @1m",
                                 "IoU3d", "IoU2d", "cent_m", "size_m", "dup", "phan");
  auto row = [&](const ObjectClassMetrics& m) {
    text += fmt::format("{:<14} {:>3} {:>3} ", m.scored ? m.class_name : m.class_name + " *", m.ground_truth,
                        m.estimated);
    for (const ThresholdScore& s : m.scores) text += fmt::format(" {:.2f}/{:.2f}/{:.2f}", s.precision, s.recall, s.f1);
    text += fmt::format("  {:>5.2f} {:>5.2f} {:>6.3f} {:>6.3f} {:>4} {:>4}\n", m.mean_iou_3d, m.mean_iou_footprint,
                        m.mean_centroid_error_m, m.mean_size_error_m, m.duplicates, m.phantoms);
  };
  for (const auto& m : metrics.per_class) row(m);
  row(metrics.all);
  text += fmt::format("duplicate rate {:.3f}\n", metrics.duplicate_rate);
  if (std::any_of(metrics.per_class.begin(), metrics.per_class.end(),
                  [](const ObjectClassMetrics& m) { return !m.scored; })) {
    text += "* not a class the detector reports: not in the totals\n";
  }
  return text;
}

std::string FormatJson(const ObjectMetrics& metrics) {
  auto one = [](const ObjectClassMetrics& m) {
    std::vector<std::string> scores;
    for (const ThresholdScore& s : m.scores) {
      scores.push_back(fmt::format(R"({{"threshold_m": {}, "true_positives": {}, "precision": {:.4f}, "recall": {:.4f}, "f1": {:.4f}}})",
                                   s.threshold_m, s.true_positives, s.precision, s.recall, s.f1));
    }
    return fmt::format(
        R"({{"class": "{}", "scored": {}, "ground_truth": {}, "estimated": {}, "count_error": {}, "scores": [{}], "matched": {}, )"
        R"("mean_iou_3d": {:.4f}, "mean_iou_footprint": {:.4f}, "mean_centroid_error_m": {:.4f}, )"
        R"("mean_size_error_m": {:.4f}, "duplicates": {}, "phantoms": {}}})",
        m.class_name, m.scored, m.ground_truth, m.estimated, m.estimated - m.ground_truth, fmt::join(scores, ", "), m.matched,
        m.mean_iou_3d, m.mean_iou_footprint, m.mean_centroid_error_m, m.mean_size_error_m, m.duplicates, m.phantoms);
  };
  std::vector<std::string> classes;
  for (const auto& m : metrics.per_class) classes.push_back(one(m));
  return fmt::format(R"({{"schema": "amaius.eval.objects/1", "per_class": [{}], "all": {}, "duplicate_rate": {:.4f}}})",
                     fmt::join(classes, ", "), one(metrics.all), metrics.duplicate_rate);
}

std::string FormatText(const PassageMetrics& metrics) {
  std::string text = fmt::format("{:<28} {:>8} {:>8} {:>8}  verdict\n", "passage", "true_m", "est_m", "error_m");
  for (const PassageMatch& p : metrics.passages) {
    text += p.found ? fmt::format("{:<28} {:>8.3f} {:>8.3f} {:>+8.3f}  {} -> {}\n", p.name, p.true_width_m,
                                  p.estimated_width_m, p.error_m, VerdictName(WidthVerdict(p.true_width_m)),
                                  VerdictName(WidthVerdict(p.estimated_width_m)))
                    : fmt::format("{:<28} {:>8.3f} {:>8} {:>8}  {} -> missed\n", p.name, p.true_width_m, "-", "-",
                                  VerdictName(WidthVerdict(p.true_width_m)));
  }
  text += fmt::format("mean absolute error {:.3f} m\nconfusion (rows true, columns estimated: pass pinch fail missed)\n",
                      metrics.mean_absolute_error_m);
  for (size_t i = 0; i < 3; ++i) {
    text += fmt::format("  {:<6} {:>4} {:>4} {:>4} {:>4}\n", VerdictName(static_cast<Verdict>(i)), metrics.confusion[i][0],
                        metrics.confusion[i][1], metrics.confusion[i][2], metrics.confusion[i][3]);
  }
  return text;
}

std::string FormatJson(const PassageMetrics& metrics) {
  std::vector<std::string> passages, rows;
  for (const PassageMatch& p : metrics.passages) {
    passages.push_back(fmt::format(R"({{"name": "{}", "true_width_m": {:.4f}, "found": {}, "estimated_width_m": {:.4f}, "error_m": {:.4f}}})",
                                   p.name, p.true_width_m, p.found, p.estimated_width_m, p.error_m));
  }
  for (const auto& row : metrics.confusion) rows.push_back(fmt::format("[{}]", fmt::join(row, ", ")));
  return fmt::format(R"({{"schema": "amaius.eval.passages/1", "passages": [{}], "mean_absolute_error_m": {:.4f}, )"
                     R"("confusion_labels": ["pass", "pinch", "fail", "missed"], "confusion": [{}]}})",
                     fmt::join(passages, ", "), metrics.mean_absolute_error_m, fmt::join(rows, ", "));
}

}  // namespace amaius
