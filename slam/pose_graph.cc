#include "slam/pose_graph.h"

#include <algorithm>

#include "slam/centre_terms.h"

namespace amaius::slam {

Eigen::Isometry3d PoseParameters::CamFromWorld() const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = t;
  return pose;
}

KeyFramePoses PosesOf(const std::vector<KeyFrame*>& keyframes) {
  KeyFramePoses poses;
  for (KeyFrame* kf : keyframes)
    poses[kf] = {Eigen::Quaterniond(kf->cam_from_world.linear()).normalized(),
                 kf->cam_from_world.translation()};
  return poses;
}

void ForEachPoseGraphEdge(const std::vector<KeyFrame*>& keyframes, const PoseGraphEdge& visit) {
  constexpr int kStrongCovisibility = 100;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    KeyFrame* kf = keyframes[k];
    KeyFrame* before = k > 0 ? keyframes[k - 1] : nullptr;
    if (before != nullptr) {
      const auto shared = kf->covisibility.find(before);
      visit(before, kf, shared == kf->covisibility.end() ? 0 : shared->second);
    }
    for (auto& [other, weight] : kf->covisibility)
      if (other->id < kf->id && weight >= kStrongCovisibility && !other->bad && other != before)
        visit(other, kf, weight);
  }
}

double UnsharedSigmaM(const TelemetryTerms& telemetry, const KeyFrame& older, const KeyFrame& newer,
                      double sigma_m) {
  if (!telemetry.displacements) return sigma_m;
  const auto measured = telemetry.displacements(older.t_s, newer.t_s);
  return measured ? std::max(sigma_m, measured->sigma_m.maxCoeff()) : sigma_m;
}

void AddHeightTerms(ceres::Problem& problem, const std::vector<KeyFrame*>& keyframes,
                    KeyFramePoses& poses, KeyFrame* origin, const HeightSource& heights) {
  if (!heights) return;
  for (KeyFrame* kf : keyframes) {
    if (kf == origin) continue;
    PoseParameters& p = poses.at(kf);
    if (const auto measured = heights(kf->t_s))
      problem.AddResidualBlock(HeightError::Create(*measured), new ceres::HuberLoss(3.0),
                               p.q.coeffs().data(), p.t.data());
  }
}

void SolvePoseGraph(ceres::Problem& problem, KeyFramePoses& poses, KeyFrame* origin,
                    int iterations) {
  static ceres::EigenQuaternionManifold quaternion_manifold;  // stateless, shared
  for (auto& [kf, p] : poses) {
    if (!problem.HasParameterBlock(p.q.coeffs().data())) continue;
    problem.SetManifold(p.q.coeffs().data(), &quaternion_manifold);
    if (kf == origin) {
      problem.SetParameterBlockConstant(p.q.coeffs().data());
      problem.SetParameterBlockConstant(p.t.data());
    }
  }
  ceres::Solver::Options options;
  options.max_num_iterations = iterations;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
}

KeyFrame* AnchorOf(const MapPoint& point, const KeyFramePoses& poses) {
  if (point.reference != nullptr && poses.count(point.reference)) return point.reference;
  if (point.observations.empty()) return nullptr;
  KeyFrame* first = point.observations.begin()->first;
  return poses.count(first) ? first : nullptr;
}

}  // namespace amaius::slam
