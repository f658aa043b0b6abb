#include "sim/trajectory_metrics.h"

#include <Eigen/SVD>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace amaius {

std::vector<std::pair<size_t, size_t>> AssociateByTime(const Trajectory& ground_truth,
                                                       const Trajectory& estimate,
                                                       double max_diff_s, double offset_s) {
  std::vector<double> stamps;
  for (const StampedPose& pose : ground_truth) stamps.push_back(pose.t_s);
  if (!std::is_sorted(stamps.begin(), stamps.end())) {
    throw std::runtime_error("ground-truth stamps are not in time order");
  }
  std::set<size_t> used;
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t e = 0; e < estimate.size(); ++e) {
    const double t = estimate[e].t_s + offset_s;
    const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
    std::optional<size_t> best;
    double best_diff = max_diff_s;
    // Nearest unused stamps on either side.
    for (auto [start, step] : {std::pair<long, long>{it - stamps.begin(), 1},
                               std::pair<long, long>{it - stamps.begin() - 1, -1}}) {
      for (long g = start; g >= 0 && g < static_cast<long>(stamps.size()); g += step) {
        const double diff = std::abs(stamps[static_cast<size_t>(g)] - t);
        if (diff > best_diff) break;
        if (used.count(static_cast<size_t>(g)) != 0) continue;
        best = static_cast<size_t>(g);
        best_diff = diff;
        break;
      }
    }
    if (best) {
      used.insert(*best);
      pairs.emplace_back(*best, e);
    }
  }
  return pairs;
}

ErrorStats Summarise(std::vector<double> errors) {
  ErrorStats stats;
  stats.count = errors.size();
  if (errors.empty()) return stats;
  std::sort(errors.begin(), errors.end());
  double sum = 0, sum_squares = 0;
  for (double e : errors) {
    sum += e;
    sum_squares += e * e;
  }
  const double n = static_cast<double>(errors.size());
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_squares / n);
  stats.std = std::sqrt(std::max(0.0, sum_squares / n - stats.mean * stats.mean));
  stats.min = errors.front();
  stats.max = errors.back();
  const size_t middle = errors.size() / 2;
  stats.median = errors.size() % 2 ? errors[middle] : 0.5 * (errors[middle - 1] + errors[middle]);
  return stats;
}

TrajectoryEvaluation EvaluateTrajectory(const Trajectory& ground_truth, const Trajectory& estimate,
                                        Alignment alignment, double max_diff_s, double offset_s,
                                        const RpeOptions& rpe) {
  const auto pairs = AssociateByTime(ground_truth, estimate, max_diff_s, offset_s);
  if (pairs.size() < 3) {
    throw std::runtime_error(fmt::format(
        "only {} poses associate within {} s: check the time stamps, --max-diff and --offset",
        pairs.size(), max_diff_s));
  }
  std::vector<Eigen::Vector3d> truth_positions, estimate_positions;
  for (const auto& [g, e] : pairs) {
    truth_positions.push_back(ground_truth[g].world_from_cam.translation());
    estimate_positions.push_back(estimate[e].world_from_cam.translation());
  }
  TrajectoryEvaluation result;
  result.pairs = pairs.size();
  result.alignment = alignment;
  if (alignment != Alignment::kNone) {
    const auto aligned =
        AlignUmeyama(estimate_positions, truth_positions, alignment == Alignment::kSim3);
    if (!aligned) throw std::runtime_error("the estimate is degenerate (all poses on a line)");
    result.ground_truth_from_estimate = *aligned;
  }
  const Similarity3& align = result.ground_truth_from_estimate;

  Eigen::Matrix3d rotation_sum = Eigen::Matrix3d::Zero();
  for (const auto& [g, e] : pairs)
    rotation_sum += ground_truth[g].world_from_cam.linear() * estimate[e].world_from_cam.linear().transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation_sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Vector3d estimate_up_in_truth = svd.matrixU() * fix * svd.matrixV().transpose() * Eigen::Vector3d::UnitZ();
  result.gravity_error_deg = std::acos(std::clamp(estimate_up_in_truth.z(), -1.0, 1.0)) * 180 / M_PI;

  std::vector<double> position_errors;
  for (size_t i = 0; i < pairs.size(); ++i) {
    position_errors.push_back((truth_positions[i] - align * estimate_positions[i]).norm());
  }
  result.ate_m = Summarise(position_errors);

  // RPE between pair i and the first pair at least delta later (in seconds or pairs).
  auto aligned_pose = [&](size_t e) {
    Eigen::Isometry3d pose = estimate[e].world_from_cam;
    pose.translation() = align * pose.translation();
    pose.linear() = align.rotation * pose.linear();
    return pose;
  };
  std::vector<double> translation_errors, rotation_errors;
  for (size_t i = 0; i < pairs.size(); ++i) {
    size_t j = i + 1;
    if (rpe.delta_in_frames) {
      j = i + static_cast<size_t>(std::max(1.0, rpe.delta));
    } else {
      while (j < pairs.size() &&
             estimate[pairs[j].second].t_s - estimate[pairs[i].second].t_s < rpe.delta) {
        ++j;
      }
    }
    if (j >= pairs.size()) break;
    const Eigen::Isometry3d truth_motion = ground_truth[pairs[i].first].world_from_cam.inverse() *
                                           ground_truth[pairs[j].first].world_from_cam;
    const Eigen::Isometry3d estimate_motion =
        aligned_pose(pairs[i].second).inverse() * aligned_pose(pairs[j].second);
    const Eigen::Isometry3d error = truth_motion.inverse() * estimate_motion;
    translation_errors.push_back(error.translation().norm());
    rotation_errors.push_back(Eigen::AngleAxisd(error.linear()).angle() * 180.0 / M_PI);
  }
  result.rpe_translation_m = Summarise(translation_errors);
  result.rpe_rotation_deg = Summarise(rotation_errors);
  result.rpe_delta = rpe.delta;
  result.rpe_delta_in_frames = rpe.delta_in_frames;
  return result;
}

namespace {

const char* AlignmentName(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone: return "none";
    case Alignment::kSe3: return "se3";
    case Alignment::kSim3: return "sim3";
  }
  return "?";
}

std::string StatsText(const char* name, const ErrorStats& s, double unit, const char* unit_name) {
  return fmt::format("{:<20} rmse {:.4f}  mean {:.4f}  median {:.4f}  std {:.4f}  min {:.4f}  max {:.4f} {} ({} values)\n",
                     name, s.rmse * unit, s.mean * unit, s.median * unit, s.std * unit,
                     s.min * unit, s.max * unit, unit_name, s.count);
}

std::string StatsJson(const ErrorStats& s) {
  return fmt::format(R"({{"rmse": {:.9g}, "mean": {:.9g}, "median": {:.9g}, "std": {:.9g}, "min": {:.9g}, "max": {:.9g}, "count": {}}})",
                     s.rmse, s.mean, s.median, s.std, s.min, s.max, s.count);
}

}  // namespace

std::string FormatText(const TrajectoryEvaluation& e) {
  std::string text = fmt::format("pairs                {}\nalignment            {}", e.pairs,
                                 AlignmentName(e.alignment));
  if (e.alignment == Alignment::kSim3) text += fmt::format(" (scale {:.4f})", e.ground_truth_from_estimate.scale);
  text += "\n";
  text += StatsText("ATE", e.ate_m, 100, "cm");
  const std::string delta = fmt::format("{} {}", e.rpe_delta, e.rpe_delta_in_frames ? "frames" : "s");
  text += StatsText(("RPE trans / " + delta).c_str(), e.rpe_translation_m, 100, "cm");
  text += StatsText(("RPE rot / " + delta).c_str(), e.rpe_rotation_deg, 1, "deg");
  text += fmt::format("gravity error        {:.3f} deg (the estimate's z against the true vertical)\n", e.gravity_error_deg);
  return text;
}

std::string FormatJson(const TrajectoryEvaluation& e) {
  const Eigen::Quaterniond q(e.ground_truth_from_estimate.rotation);
  const Eigen::Vector3d& t = e.ground_truth_from_estimate.translation;
  return fmt::format(
      R"({{"schema": "amaius.eval.traj/1", "pairs": {}, "alignment": "{}", "scale": {:.9g}, )"
      R"("rotation_xyzw": [{:.9g}, {:.9g}, {:.9g}, {:.9g}], "translation_m": [{:.9g}, {:.9g}, {:.9g}], )"
      R"("ate_m": {}, "rpe": {{"delta": {}, "delta_unit": "{}", "translation_m": {}, "rotation_deg": {}}}, )"
      R"("gravity_error_deg": {:.6g}}})",
      e.pairs, AlignmentName(e.alignment), e.ground_truth_from_estimate.scale, q.x(), q.y(), q.z(),
      q.w(), t.x(), t.y(), t.z(), StatsJson(e.ate_m), e.rpe_delta,
      e.rpe_delta_in_frames ? "frames" : "s", StatsJson(e.rpe_translation_m),
      StatsJson(e.rpe_rotation_deg), e.gravity_error_deg);
}

}  // namespace amaius
