#include "slam/loop_closer.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "slam/centre_terms.h"
#include "slam/matcher.h"
#include "slam/pose_fit.h"
#include "slam/pose_graph.h"

namespace amaius::slam {
namespace {

struct Loop {
  KeyFrame* current;
  KeyFrame* old;
  Eigen::Isometry3d current_from_old;  // measured: cam_current_from_cam_old
};

// Keyframes (older by min_age_s, unconnected) that the current one may be seeing again,
// nearest first.
std::vector<KeyFrame*> Candidates(const std::vector<KeyFrame*>& keyframes, const KeyFrame& current,
                                  const LoopClosureSettings& settings) {
  const Eigen::Vector3d centre = current.CentreWorld();
  const Eigen::Vector3d axis = current.cam_from_world.linear().row(2).transpose();
  const double min_cos = std::cos(settings.max_view_angle_deg * M_PI / 180);
  std::vector<std::pair<double, KeyFrame*>> near;
  for (KeyFrame* kf : keyframes) {
    if (kf->t_s > current.t_s - settings.min_age_s) break;
    if (current.covisibility.count(kf) || kf->cam_from_world.linear().row(2).dot(axis) < min_cos)
      continue;
    const double distance_m = (kf->CentreWorld() - centre).norm();
    if (distance_m <= settings.max_centre_distance_m) near.emplace_back(distance_m, kf);
  }
  std::stable_sort(near.begin(), near.end(), [](auto& a, auto& b) { return a.first < b.first; });
  constexpr size_t kMaxCandidates = 3;
  std::vector<KeyFrame*> out;
  for (size_t i = 0; i < std::min(near.size(), kMaxCandidates); ++i) out.push_back(near[i].second);
  return out;
}

// The points of a keyframe and its strongest neighbours.
std::vector<MapPoint*> NeighbourhoodPoints(KeyFrame& keyframe) {
  constexpr size_t kNeighbours = 10;
  std::vector<KeyFrame*> around = keyframe.BestCovisible(kNeighbours);
  around.insert(around.begin(), &keyframe);
  return PointsSeenBy(around);
}

// Measures where `current` is as the points around `old` see it.
std::optional<Loop> MeasureLoop(const MatchContext& context, KeyFrame& current, KeyFrame& old,
                                const LoopClosureSettings& settings) {
  TrackingFrame frame;
  frame.features = current.features;
  frame.cam_from_world = current.cam_from_world;
  frame.ResetMatches();
  constexpr int kMinDescriptorMatches = 20;
  if (SearchByDescriptors(old, frame, 0.75) < kMinDescriptorMatches ||
      !FitPoseToMatches(context.camera, context.orb, frame))
    return std::nullopt;
  SearchByProjection(context, frame, NeighbourhoodPoints(old), 3.0);
  OptimizePose(context.camera, context.orb, frame);
  // Only points the current keyframe does not already see witness drift.
  int inliers = 0, new_points = 0;
  for (size_t i = 0; i < frame.points.size(); ++i) {
    if (frame.points[i] == nullptr || frame.outlier[i]) continue;
    ++inliers;
    if (!frame.points[i]->observations.count(&current)) ++new_points;
  }
  if (inliers < settings.min_inliers || new_points < settings.min_inliers / 2) return std::nullopt;
  const Eigen::Isometry3d correction = frame.cam_from_world.inverse() * current.cam_from_world;
  const double correction_m = correction.translation().norm();
  const double correction_deg = Eigen::AngleAxisd(correction.linear()).angle() * 180 / M_PI;
  if (correction_m > settings.max_correction_m || correction_deg > settings.max_correction_deg)
    return std::nullopt;
  return Loop{&current, &old, frame.cam_from_world * old.cam_from_world.inverse()};
}

// cam_j_from_cam_i = T_j T_i^-1 against a measured one: rotation (radians) and translation
// (metres) of the difference, over sigma.
struct RelativePoseError {
  RelativePoseError(const Eigen::Isometry3d& j_from_i, double rotation_sigma_rad,
                    double translation_sigma_m)
      : q_measured(j_from_i.linear()),
        t_measured(j_from_i.translation()),
        inverse_rotation_sigma(1 / rotation_sigma_rad),
        inverse_translation_sigma(1 / translation_sigma_m) {}

  template <typename T>
  bool operator()(const T* qi_xyzw, const T* ti, const T* qj_xyzw, const T* tj, T* residual) const {
    const Eigen::Quaternion<T> qi(qi_xyzw[3], qi_xyzw[0], qi_xyzw[1], qi_xyzw[2]);
    const Eigen::Quaternion<T> qj(qj_xyzw[3], qj_xyzw[0], qj_xyzw[1], qj_xyzw[2]);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_i(ti), t_j(tj);
    const Eigen::Quaternion<T> q_ji = qj * qi.conjugate();
    const Eigen::Matrix<T, 3, 1> t_ji = t_j - q_ji * t_i;
    const Eigen::Quaternion<T> q_measured_inverse = q_measured.conjugate().cast<T>();
    const Eigen::Quaternion<T> q_error = q_measured_inverse * q_ji;
    const Eigen::Matrix<T, 3, 1> t_error = q_measured_inverse * (t_ji - t_measured.cast<T>());
    for (int k = 0; k < 3; ++k) {
      residual[k] = T(2) * q_error.vec()[k] * T(inverse_rotation_sigma);
      residual[3 + k] = t_error[k] * T(inverse_translation_sigma);
    }
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Isometry3d& j_from_i,
                                     double translation_sigma_m = kTranslationSigmaM) {
    return new ceres::AutoDiffCostFunction<RelativePoseError, 6, 4, 3, 4, 3>(
        new RelativePoseError(j_from_i, kRotationSigmaRad, translation_sigma_m));
  }

  static constexpr double kRotationSigmaRad = 0.01, kTranslationSigmaM = 0.01;

  Eigen::Quaterniond q_measured;
  Eigen::Vector3d t_measured;
  double inverse_rotation_sigma, inverse_translation_sigma;
};

// Spreads the loops' corrections over the keyframes: relative poses between consecutive and
// strongly covisible keyframes as they are, the loops' as measured, the heights (if any) as
// measured. Consecutive keyframes that share no points are two maps joined across a loss:
// their relative pose is the dead reckoning's, held as loosely as it is known, so that a loop
// corrects the join rather than bends the maps. Returns the new pose of each keyframe.
KeyFramePoses OptimisePoseGraph(const std::vector<KeyFrame*>& keyframes, KeyFrame* origin,
                                const std::vector<Loop>& loops, const TelemetryTerms& telemetry) {
  KeyFramePoses parameters = PosesOf(keyframes);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto add_edge = [&](KeyFrame* i, KeyFrame* j, const Eigen::Isometry3d& j_from_i,
                      double translation_sigma_m = RelativePoseError::kTranslationSigmaM) {
    PoseParameters &pi = parameters[i], &pj = parameters[j];
    problem.AddResidualBlock(RelativePoseError::Create(j_from_i, translation_sigma_m), nullptr,
                             pi.q.coeffs().data(), pi.t.data(), pj.q.coeffs().data(), pj.t.data());
  };
  // Consecutive keyframes sharing no points are held as loosely as the dead reckoning knows
  // their displacement.
  ForEachPoseGraphEdge(keyframes, [&](KeyFrame* older, KeyFrame* newer, int shared) {
    const double sigma_m = shared > 0 ? RelativePoseError::kTranslationSigmaM
                                      : UnsharedSigmaM(telemetry, *older, *newer,
                                                       RelativePoseError::kTranslationSigmaM);
    add_edge(older, newer, newer->cam_from_world * older->cam_from_world.inverse(), sigma_m);
  });
  for (const Loop& loop : loops) add_edge(loop.old, loop.current, loop.current_from_old);
  AddHeightTerms(problem, keyframes, parameters, origin, telemetry.heights);
  SolvePoseGraph(problem, parameters, origin, 20);
  return parameters;
}

}  // namespace

LoopClosureReport CloseLoops(Map& map, const Pinhole& camera, const OrbExtractor& orb,
                             const TelemetryTerms& telemetry, const LoopClosureSettings& settings) {
  LoopClosureReport report;
  const std::vector<KeyFrame*> keyframes = map.KeyFrames();
  const MatchContext context{camera, orb};
  std::vector<Loop> loops;
  for (KeyFrame* current : keyframes)
    for (KeyFrame* old : Candidates(keyframes, *current, settings))
      if (auto loop = MeasureLoop(context, *current, *old, settings)) {
        loops.push_back(*loop);
        break;
      }
  report.loops = static_cast<int>(loops.size());
  if (loops.empty()) return report;

  const auto corrected = OptimisePoseGraph(keyframes, map.keyframe_origin(), loops, telemetry);
  for (MapPoint* point : map.Points())
    if (KeyFrame* anchor = AnchorOf(*point, corrected))
      point->position_world = corrected.at(anchor).CamFromWorld().inverse() *
                              (anchor->cam_from_world * point->position_world);
  for (KeyFrame* kf : keyframes) {
    const Eigen::Isometry3d pose = corrected.at(kf).CamFromWorld();
    report.max_correction_m = std::max(report.max_correction_m,
                                       (pose.inverse().translation() - kf->CentreWorld()).norm());
    kf->cam_from_world = pose;
  }
  // The same places, now in the same place: one point each.
  for (const Loop& loop : loops) {
    const std::vector<MapPoint*> old_points = NeighbourhoodPoints(*loop.old);
    std::vector<KeyFrame*> targets{loop.current};
    for (KeyFrame* kf : loop.current->BestCovisible(10)) targets.push_back(kf);
    for (KeyFrame* kf : targets)
      if (!kf->bad) report.points_fused += Fuse(context, map, *kf, old_points, 3.0);
  }
  for (KeyFrame* kf : map.KeyFrames()) map.UpdateConnections(kf);
  for (MapPoint* point : map.Points()) map.UpdatePointAppearance(point, orb);
  report.bundle_adjustment =
      GlobalBundleAdjustment(map, camera, orb, settings.bundle_adjustment_iterations, telemetry);
  return report;
}

}  // namespace amaius::slam
