// Trajectory accuracy as the field computes it (TUM RGB-D benchmark, evo): association by
// nearest timestamp, Umeyama alignment, absolute trajectory error (ATE) and relative pose
// error (RPE).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/stamped_pose.h"
#include "core/umeyama.h"

namespace amaius {

enum class Alignment { kNone, kSe3, kSim3 };

// Pairs of indices (ground truth, estimate). Each estimate pose takes the ground-truth pose
// nearest in time (estimate stamps shifted by offset_s) within max_diff_s; a ground-truth
// stamp is never used twice.
std::vector<std::pair<size_t, size_t>> AssociateByTime(const Trajectory& ground_truth,
                                                       const Trajectory& estimate,
                                                       double max_diff_s, double offset_s = 0);

struct ErrorStats {
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
  size_t count = 0;
};
ErrorStats Summarise(std::vector<double> errors);

struct RpeOptions {
  double delta = 1.0;
  bool delta_in_frames = false;  // delta counts associated pairs instead of seconds
};

struct TrajectoryEvaluation {
  size_t pairs = 0;
  Alignment alignment = Alignment::kSim3;
  Similarity3 ground_truth_from_estimate;  // the alignment applied to the estimate
  ErrorStats ate_m;                        // position error after alignment
  ErrorStats rpe_translation_m;
  ErrorStats rpe_rotation_deg;
  double rpe_delta = 0;
  bool rpe_delta_in_frames = false;
  // How far the estimate's world z is from the true vertical: the angle between z and
  // R z, where R (chordal mean of R_truth R_estimate^T over the pairs) turns the estimate's
  // world into the truth's. Meaningful when both worlds are meant to be z up.
  double gravity_error_deg = 0;
};

// Throws std::runtime_error when fewer than 3 poses associate or the alignment is degenerate.
TrajectoryEvaluation EvaluateTrajectory(const Trajectory& ground_truth, const Trajectory& estimate,
                                        Alignment alignment, double max_diff_s, double offset_s,
                                        const RpeOptions& rpe);

std::string FormatText(const TrajectoryEvaluation& evaluation);
std::string FormatJson(const TrajectoryEvaluation& evaluation);

}  // namespace amaius
