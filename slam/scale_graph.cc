#include "slam/scale_graph.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "slam/centre_terms.h"
#include "slam/pose_graph.h"

namespace amaius::slam {
namespace {

constexpr double kRotationSigmaRad = 0.01, kTranslationSigmaM = 0.01;
// Two keyframes' scales differ by about this over the square root of the points they share.
constexpr double kScaleSigmaRootPoints = 0.3;
// Consecutive keyframes sharing no point (maps joined across a loss): their scales are tied
// only this loosely, their poses as loosely as the dead reckoning knows them.
constexpr double kUnsharedScaleSigma = 1.0;

// Keyframe j's pose seen from keyframe i (Sim(3): cam_from_world (q, t) and a log scale s
// each) against the map's as it was: the relative rotation, j's centre in i's camera (the
// map's offset scaled by the two keyframes' mean scale) and the difference of their scales.
struct RelativeSim3Error {
  RelativeSim3Error(const Eigen::Isometry3d& cam_i_from_world,
                    const Eigen::Isometry3d& cam_j_from_world, double translation_sigma_m,
                    double scale_sigma)
      : q_ji(Eigen::Quaterniond(cam_j_from_world.linear() * cam_i_from_world.linear().transpose())),
        centre_j_in_i(cam_i_from_world * cam_j_from_world.inverse().translation()),
        inverse_translation_sigma(1 / translation_sigma_m),
        inverse_scale_sigma(1 / scale_sigma) {}

  template <typename T>
  bool operator()(const T* qi_xyzw, const T* ti, const T* si, const T* qj_xyzw, const T* tj,
                  const T* sj, T* residual) const {
    const Eigen::Quaternion<T> qi(qi_xyzw[3], qi_xyzw[0], qi_xyzw[1], qi_xyzw[2]);
    const Eigen::Quaternion<T> qj(qj_xyzw[3], qj_xyzw[0], qj_xyzw[1], qj_xyzw[2]);
    const Eigen::Quaternion<T> q_error = q_ji.conjugate().cast<T>() * (qj * qi.conjugate());
    const Eigen::Matrix<T, 3, 1> centre =
        qi * CentreOf(qj_xyzw, tj) + Eigen::Map<const Eigen::Matrix<T, 3, 1>>(ti);
    const T scale = exp((si[0] + sj[0]) / T(2));
    for (int k = 0; k < 3; ++k) {
      residual[k] = T(2) * q_error.vec()[k] / T(kRotationSigmaRad);
      residual[3 + k] = (centre[k] - scale * T(centre_j_in_i[k])) * T(inverse_translation_sigma);
    }
    residual[6] = (sj[0] - si[0]) * T(inverse_scale_sigma);
    return true;
  }

  static ceres::CostFunction* Create(const KeyFrame& i, const KeyFrame& j,
                                     double translation_sigma_m, double scale_sigma) {
    return new ceres::AutoDiffCostFunction<RelativeSim3Error, 7, 4, 3, 1, 4, 3, 1>(
        new RelativeSim3Error(i.cam_from_world, j.cam_from_world, translation_sigma_m,
                              scale_sigma));
  }

  Eigen::Quaterniond q_ji;
  Eigen::Vector3d centre_j_in_i;
  double inverse_translation_sigma, inverse_scale_sigma;
};

// Two keyframe centres against the telemetry's displacement between them, with the velocity
// bias it was taken with replaced by the graph's (a map whose scale crept also misleads the
// bias the live alignment estimated: a forward bias passes for a shorter leg).
struct BiasedDisplacementError {
  explicit BiasedDisplacementError(const MeasuredDisplacement& m) : measured(m) {}

  template <typename T>
  bool operator()(const T* qi_xyzw, const T* ti, const T* qj_xyzw, const T* tj, const T* bias,
                  T* residual) const {
    const Eigen::Matrix<T, 3, 1> d = CentreOf(qj_xyzw, tj) - CentreOf(qi_xyzw, ti);
    const Eigen::Matrix<T, 2, 1> bias_change(bias[0] - T(measured.bias_m_s.x()),
                                             bias[1] - T(measured.bias_m_s.y()));
    const Eigen::Matrix<T, 2, 1> shift = -(measured.heading_integral_s.cast<T>() * bias_change);
    for (int k = 0; k < 3; ++k) {
      const T expected = T(measured.displacement_m[k]) + (k < 2 ? shift[k] : T(0));
      residual[k] = (d[k] - expected) / T(measured.sigma_m[k]);
    }
    return true;
  }

  static ceres::CostFunction* Create(const MeasuredDisplacement& m) {
    return new ceres::AutoDiffCostFunction<BiasedDisplacementError, 3, 4, 3, 4, 3, 2>(
        new BiasedDisplacementError(m));
  }

  MeasuredDisplacement measured;
};

// The bias against its prior (zero, as the alignment has it).
struct BiasPriorError {
  template <typename T>
  bool operator()(const T* bias, T* residual) const {
    residual[0] = bias[0] / T(sigma_m_s);
    residual[1] = bias[1] / T(sigma_m_s);
    return true;
  }
  double sigma_m_s;
};

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// Moves the map to the graph's solution: each keyframe to its pose, each point with its
// anchor keyframe, scaled about it; a culled keyframe's offset from its parent and the frames
// placed from it scale with its nearest good ancestor.
void Apply(Map& map, const std::vector<KeyFrame*>& keyframes, const KeyFramePoses& poses,
           const std::unordered_map<KeyFrame*, double>& log_scales) {
  auto scale_of = [&](KeyFrame* kf) { return std::exp(log_scales.at(kf)); };
  for (MapPoint* point : map.Points()) {
    KeyFrame* anchor = AnchorOf(*point, poses);
    if (anchor == nullptr) continue;
    const double scale = scale_of(anchor);
    const Eigen::Isometry3d after = poses.at(anchor).CamFromWorld();
    const Eigen::Isometry3d& before = anchor->cam_from_world;
    point->position_world = after.inverse() * (scale * (before * point->position_world));
    point->normal = after.linear().transpose() * (before.linear() * point->normal);
    point->min_distance_m *= scale;
    point->max_distance_m *= scale;
  }
  map.ForEachCulledKeyFrame([&](KeyFrame& culled) {
    KeyFrame* ancestor = culled.parent;
    while (ancestor != nullptr && ancestor->bad) ancestor = ancestor->parent;
    if (ancestor == nullptr || !poses.count(ancestor)) return;
    const double scale = scale_of(ancestor);
    culled.cam_from_parent.translation() *= scale;
    culled.scale_correction *= scale;
  });
  for (KeyFrame* kf : keyframes) {
    kf->cam_from_world = poses.at(kf).CamFromWorld();
    kf->scale_correction *= scale_of(kf);
  }
}

}  // namespace

ScaleGraphReport CorrectScaleDrift(Map& map, const TelemetryTerms& telemetry,
                                   const ScaleGraphSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  ScaleGraphReport report;
  const std::vector<KeyFrame*> keyframes = map.KeyFrames();
  if (!telemetry.displacements || keyframes.size() < 3) return report;
  KeyFramePoses poses = PosesOf(keyframes);
  std::unordered_map<KeyFrame*, double> log_scales;
  for (KeyFrame* kf : keyframes) log_scales[kf] = 0;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto add_edge = [&](KeyFrame* i, KeyFrame* j, double translation_sigma_m, double scale_sigma) {
    PoseParameters &pi = poses.at(i), &pj = poses.at(j);
    problem.AddResidualBlock(RelativeSim3Error::Create(*i, *j, translation_sigma_m, scale_sigma),
                             nullptr, pi.q.coeffs().data(), pi.t.data(), &log_scales.at(i),
                             pj.q.coeffs().data(), pj.t.data(), &log_scales.at(j));
  };
  ForEachPoseGraphEdge(keyframes, [&](KeyFrame* older, KeyFrame* newer, int shared) {
    if (shared > 0) {
      add_edge(older, newer, kTranslationSigmaM, kScaleSigmaRootPoints / std::sqrt(shared));
      return;
    }
    add_edge(older, newer, UnsharedSigmaM(telemetry, *older, *newer, kTranslationSigmaM),
             kUnsharedScaleSigma);
  });
  Eigen::Vector2d bias_m_s = Eigen::Vector2d::Zero();
  for (size_t k = 0; k + 1 < keyframes.size(); ++k) {
    const auto measured = telemetry.displacements(keyframes[k]->t_s, keyframes[k + 1]->t_s);
    if (!measured) continue;
    if (report.displacements++ == 0) bias_m_s = measured->bias_m_s;
    PoseParameters &a = poses.at(keyframes[k]), &b = poses.at(keyframes[k + 1]);
    // Huber at 3 sigma, as in bundle adjustment.
    problem.AddResidualBlock(BiasedDisplacementError::Create(*measured), new ceres::HuberLoss(3.0),
                             a.q.coeffs().data(), a.t.data(), b.q.coeffs().data(), b.t.data(),
                             bias_m_s.data());
  }
  if (report.displacements > 0 && settings.bias_sigma_m_s > 0)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BiasPriorError, 2, 2>(
                                 new BiasPriorError{settings.bias_sigma_m_s}),
                             nullptr, bias_m_s.data());
  KeyFrame* origin = map.keyframe_origin();
  AddHeightTerms(problem, keyframes, poses, origin, telemetry.heights);
  SolvePoseGraph(problem, poses, origin, settings.iterations);

  std::vector<double> solved;
  for (KeyFrame* kf : keyframes) solved.push_back(log_scales.at(kf));
  const double median = Median(solved);
  const auto [lowest, highest] = std::minmax_element(solved.begin(), solved.end());
  report.keyframes = static_cast<int>(keyframes.size());
  report.bias_m_s = bias_m_s;
  report.min_scale = std::exp(*lowest - median);
  report.max_scale = std::exp(*highest - median);
  report.applied = report.max_scale / report.min_scale > 1 + settings.min_span;
  if (report.applied) Apply(map, keyframes, poses, log_scales);
  report.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace amaius::slam
