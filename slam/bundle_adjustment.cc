#include "slam/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>

#include "slam/centre_terms.h"
#include "slam/two_view_geometry.h"

namespace amaius::slam {
namespace {

// Reprojection residual of a world point through cam_from_world (q, t), over sigma.
struct ReprojectionError {
  ReprojectionError(const Pinhole& camera, const Eigen::Vector2d& observed_px, double sigma)
      : fx(camera.fx),
        fy(camera.fy),
        cx(camera.cx),
        cy(camera.cy),
        u(observed_px.x()),
        v(observed_px.y()),
        inverse_sigma(1.0 / sigma) {}

  template <typename T>
  bool operator()(const T* q_xyzw, const T* t, const T* point_world, T* residual) const {
    const Eigen::Quaternion<T> q(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]);
    const Eigen::Matrix<T, 3, 1> p = q * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(point_world) +
                                     Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
    if (p.z() <= T(1e-6)) {  // behind the camera: a large, smooth penalty
      residual[0] = T(1e3);
      residual[1] = T(1e3);
      return true;
    }
    residual[0] = (T(fx) * p.x() / p.z() + T(cx) - T(u)) * T(inverse_sigma);
    residual[1] = (T(fy) * p.y() / p.z() + T(cy) - T(v)) * T(inverse_sigma);
    return true;
  }

  static ceres::CostFunction* Create(const Pinhole& camera, const Eigen::Vector2d& px,
                                     double sigma) {
    return new ceres::AutoDiffCostFunction<ReprojectionError, 2, 4, 3, 3>(
        new ReprojectionError(camera, px, sigma));
  }

  double fx, fy, cx, cy, u, v, inverse_sigma;
};

double Chi2(const Pinhole& camera, const Eigen::Isometry3d& cam_from_world,
            const Eigen::Vector3d& p_world, const Eigen::Vector2d& px, double sigma2,
            bool* behind = nullptr) {
  const Eigen::Vector3d p = cam_from_world * p_world;
  if (behind != nullptr) *behind = p.z() <= 0;
  if (p.z() <= 0) return 1e9;
  return (camera.Project(p) - px).squaredNorm() / sigma2;
}

struct PoseBlock {
  std::array<double, 4> q{};  // x y z w
  std::array<double, 3> t{};
  explicit PoseBlock(const Eigen::Isometry3d& cam_from_world = Eigen::Isometry3d::Identity()) {
    const Eigen::Quaterniond quaternion(cam_from_world.linear());
    q = {quaternion.x(), quaternion.y(), quaternion.z(), quaternion.w()};
    t = {cam_from_world.translation().x(), cam_from_world.translation().y(),
         cam_from_world.translation().z()};
  }
  Eigen::Isometry3d Pose() const {
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
    out.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
    return out;
  }
};

ceres::Solver::Options SolverOptions(int iterations) {
  ceres::Solver::Options options;
  options.max_num_iterations = iterations;
  options.linear_solver_type = ceres::SPARSE_SCHUR;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

struct Observation {
  size_t pose, point;
  Eigen::Vector2d px;
  double sigma2;
  KeyFrame* keyframe;
  MapPoint* map_point;
};

struct Displacement {
  size_t from_pose, to_pose;
  MeasuredDisplacement measured;
};

struct Height {
  size_t pose;
  MeasuredHeight measured;
};

struct Heading {
  size_t pose;
  MeasuredHeading measured;
};

struct Problem {
  std::vector<Displacement> displacements;
  std::vector<Height> heights;
  std::vector<Heading> headings;
  double heading_offset_rad = 0;  // the map's heading less the attitude's
  std::vector<PoseBlock> poses;
  std::vector<char> pose_fixed;
  std::vector<KeyFrame*> keyframes;
  std::vector<Eigen::Vector3d> points;
  std::vector<MapPoint*> map_points;
  std::vector<Observation> observations;
};

// Collects poses, points and observations of the given keyframes; `fixed` ones hold still.
Problem Collect(const std::vector<KeyFrame*>& free_keyframes,
                const std::vector<KeyFrame*>& fixed_keyframes, const std::vector<MapPoint*>& points,
                const OrbExtractor& orb) {
  Problem problem;
  std::unordered_map<const KeyFrame*, size_t> pose_index;
  auto add_pose = [&](KeyFrame* kf, bool fixed) {
    pose_index[kf] = problem.poses.size();
    problem.poses.emplace_back(kf->cam_from_world);
    problem.pose_fixed.push_back(fixed ? 1 : 0);
    problem.keyframes.push_back(kf);
  };
  for (KeyFrame* kf : free_keyframes) add_pose(kf, false);
  for (KeyFrame* kf : fixed_keyframes) add_pose(kf, true);
  for (MapPoint* point : points) {
    const size_t index = problem.points.size();
    problem.points.push_back(point->position_world);
    problem.map_points.push_back(point);
    for (auto& [kf, keypoint] : point->observations) {
      auto it = pose_index.find(kf);
      if (it == pose_index.end()) continue;
      const auto k = static_cast<size_t>(keypoint);
      problem.observations.push_back({it->second, index, kf->features.points_px[k],
                                      orb.sigma2(kf->features.levels[k]), kf, point});
    }
  }
  return problem;
}

// Ties consecutive keyframes in time (at least one of each pair free) to the telemetry's
// displacement between them, with `heights` each free keyframe to its measured height, and
// every keyframe to its measured heading, up to one offset.
void AddTelemetryTerms(const TelemetryTerms& telemetry, bool heights, Problem& problem,
                       BaReport& report) {
  if (telemetry.displacements) {
    std::vector<size_t> order(problem.poses.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return problem.keyframes[a]->t_s < problem.keyframes[b]->t_s;
    });
    for (size_t k = 0; k + 1 < order.size(); ++k) {
      const size_t a = order[k], b = order[k + 1];
      if (problem.pose_fixed[a] && problem.pose_fixed[b]) continue;
      if (const auto measured =
              telemetry.displacements(problem.keyframes[a]->t_s, problem.keyframes[b]->t_s))
        problem.displacements.push_back({a, b, *measured});
    }
    report.displacements = static_cast<int>(problem.displacements.size());
  }
  if (heights && telemetry.heights) {
    for (size_t i = 0; i < problem.poses.size(); ++i)
      if (!problem.pose_fixed[i])
        if (const auto measured = telemetry.heights(problem.keyframes[i]->t_s))
          problem.heights.push_back({i, *measured});
    report.heights = static_cast<int>(problem.heights.size());
  }
  if (telemetry.headings) {
    // Fixed keyframes too: with the offset free, they set it, and the free ones turn as the
    // attitude turned since.
    for (size_t i = 0; i < problem.poses.size(); ++i)
      if (const auto measured = telemetry.headings(problem.keyframes[i]->t_s))
        problem.headings.push_back({i, *measured});
    report.headings = static_cast<int>(problem.headings.size());
  }
}

void Solve(Problem& problem, const Pinhole& camera, int iterations, const std::atomic<bool>* abort,
           double max_seconds) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres::EigenQuaternionManifold quaternion_manifold;
  const double huber = std::sqrt(kChi2Mono);
  for (const Observation& o : problem.observations) {
    ceres_problem.AddResidualBlock(ReprojectionError::Create(camera, o.px, std::sqrt(o.sigma2)),
                                   new ceres::HuberLoss(huber), problem.poses[o.pose].q.data(),
                                   problem.poses[o.pose].t.data(), problem.points[o.point].data());
  }
  for (Displacement& d : problem.displacements) {
    ceres_problem.AddResidualBlock(
        DisplacementError::Create(d.measured), new ceres::HuberLoss(3.0),
        problem.poses[d.from_pose].q.data(), problem.poses[d.from_pose].t.data(),
        problem.poses[d.to_pose].q.data(), problem.poses[d.to_pose].t.data());
  }
  // Huber at 3 sigma: a height that jumps (the drone passing over a table) pulls only so hard.
  for (const Height& h : problem.heights)
    ceres_problem.AddResidualBlock(HeightError::Create(h.measured), new ceres::HuberLoss(3.0),
                                   problem.poses[h.pose].q.data(), problem.poses[h.pose].t.data());
  for (const Heading& h : problem.headings)
    ceres_problem.AddResidualBlock(HeadingError::Create(h.measured), new ceres::HuberLoss(3.0),
                                   problem.poses[h.pose].q.data(), &problem.heading_offset_rad);
  for (size_t i = 0; i < problem.poses.size(); ++i) {
    double* q = problem.poses[i].q.data();
    double* t = problem.poses[i].t.data();
    if (!ceres_problem.HasParameterBlock(q)) continue;
    ceres_problem.SetManifold(q, &quaternion_manifold);
    if (problem.pose_fixed[i]) {
      ceres_problem.SetParameterBlockConstant(q);
      ceres_problem.SetParameterBlockConstant(t);
    }
  }
  ceres::Solver::Options options = SolverOptions(iterations);
  options.max_solver_time_in_seconds = max_seconds;
  struct AbortCallback : ceres::IterationCallback {
    const std::atomic<bool>* abort;
    explicit AbortCallback(const std::atomic<bool>* a) : abort(a) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
      return abort != nullptr && abort->load() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                               : ceres::SOLVER_CONTINUE;
    }
  } callback(abort);
  options.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &ceres_problem, &summary);
}

// Writes the solution back and drops observations that stay outliers.
int Apply(Problem& problem, Map& map, const Pinhole& camera, const OrbExtractor& orb) {
  for (size_t i = 0; i < problem.poses.size(); ++i)
    if (!problem.pose_fixed[i]) problem.keyframes[i]->cam_from_world = problem.poses[i].Pose();
  for (size_t i = 0; i < problem.points.size(); ++i)
    if (!problem.map_points[i]->bad) problem.map_points[i]->position_world = problem.points[i];
  int removed = 0;
  for (const Observation& o : problem.observations) {
    if (o.map_point->bad || o.keyframe->bad) continue;
    bool behind = false;
    const double chi2 = Chi2(camera, o.keyframe->cam_from_world, o.map_point->position_world, o.px,
                             o.sigma2, &behind);
    if (chi2 > kChi2Mono || behind) {
      map.EraseObservation(o.map_point, o.keyframe);
      ++removed;
    }
  }
  for (MapPoint* point : problem.map_points) map.UpdatePointAppearance(point, orb);
  return removed;
}

}  // namespace

int OptimizePose(const Pinhole& camera, const OrbExtractor& orb, TrackingFrame& frame,
                 const std::optional<CentrePrior>& prior) {
  // Gauss-Newton on SE(3) with a left perturbation (p' = exp(w) p + v), Huber-weighted; a
  // 6x6 system per iteration is far cheaper than a general solver for this one pose.
  std::vector<size_t> matched;
  for (size_t i = 0; i < frame.points.size(); ++i)
    if (frame.points[i] != nullptr && !frame.points[i]->bad) matched.push_back(i);
  if (matched.size() < 3) return 0;
  const double huber = std::sqrt(kChi2Mono);
  Eigen::Isometry3d pose = frame.cam_from_world;
  for (size_t i : matched) frame.outlier[i] = 0;
  int inliers = 0;
  constexpr int kRounds = 4, kIterations = 10;
  for (int round = 0; round < kRounds; ++round) {
    const bool robust = round + 1 < kRounds;
    for (int iteration = 0; iteration < kIterations; ++iteration) {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      int used = 0;
      for (size_t i : matched) {
        if (frame.outlier[i]) continue;
        const Eigen::Vector3d p = pose * frame.points[i]->position_world;
        if (p.z() <= 1e-6) continue;
        const double inverse_z = 1 / p.z();
        const Eigen::Vector2d error = camera.Project(p) - frame.features.points_px[i];
        const double information = 1 / orb.sigma2(frame.features.levels[i]);
        const double chi = std::sqrt(error.squaredNorm() * information);
        const double weight = information * (robust && chi > huber ? huber / chi : 1.0);
        Eigen::Matrix<double, 2, 3> projection;
        projection << camera.fx * inverse_z, 0, -camera.fx * p.x() * inverse_z * inverse_z, 0,
            camera.fy * inverse_z, -camera.fy * p.y() * inverse_z * inverse_z;
        Eigen::Matrix<double, 3, 6> point_jacobian;
        point_jacobian << Skew(-p), Eigen::Matrix3d::Identity();
        const Eigen::Matrix<double, 2, 6> J = projection * point_jacobian;
        H += weight * J.transpose() * J;
        g += weight * J.transpose() * error;
        ++used;
      }
      if (used < 3) break;
      if (prior) {
        // C = -R^T t; under p' = exp(w) p + v, dC/dw = 0 and dC/dv = -R^T at the current pose.
        const Eigen::Matrix3d R = pose.linear();
        const Eigen::Vector3d error = -R.transpose() * pose.translation() - prior->centre_world;
        const Eigen::Matrix3d information =
            prior->sigma_m.cwiseProduct(prior->sigma_m).cwiseInverse().asDiagonal();
        H.bottomRightCorner<3, 3>() += R * information * R.transpose();
        g.tail<3>() += -R * information * error;
      }
      const Eigen::Matrix<double, 6, 1> step = H.ldlt().solve(-g);
      if (!step.allFinite()) break;
      Eigen::Isometry3d update = Eigen::Isometry3d::Identity();
      const double angle = step.head<3>().norm();
      if (angle > 1e-12)
        update.linear() = Eigen::AngleAxisd(angle, step.head<3>() / angle).toRotationMatrix();
      update.translation() = step.tail<3>();
      pose = update * pose;
      if (step.squaredNorm() < 1e-12) break;
    }
    // Reclassify every match, so an early outlier can come back.
    inliers = 0;
    for (size_t i : matched) {
      const double chi2 = Chi2(camera, pose, frame.points[i]->position_world,
                               frame.features.points_px[i], orb.sigma2(frame.features.levels[i]));
      frame.outlier[i] = chi2 > kChi2Mono ? 1 : 0;
      inliers += frame.outlier[i] ? 0 : 1;
    }
    if (inliers < 10) break;
  }
  // Keep the rotation orthonormal after many small updates.
  pose.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();
  frame.cam_from_world = pose;
  return inliers;
}

BaReport LocalBundleAdjustment(Map& map, KeyFrame* keyframe, const Pinhole& camera,
                               const OrbExtractor& orb, const LocalBaSettings& settings,
                               const std::atomic<bool>* abort, const TelemetryTerms& telemetry) {
  BaReport report;
  Problem problem;
  uint64_t generation = 0;
  bool metric = false;
  {
    std::lock_guard lock(map.mutex);
    if (keyframe->bad) return report;
    std::vector<KeyFrame*> local{keyframe};
    for (KeyFrame* kf : keyframe->covisible_by_weight)
      if (!kf->bad) local.push_back(kf);
    std::set<KeyFrame*, ById> local_set(local.begin(), local.end());
    const std::vector<MapPoint*> points = PointsSeenBy(local);
    std::set<KeyFrame*, ById> fixed_set;
    for (MapPoint* p : points)
      for (auto& [kf, index] : p->observations)
        if (!kf->bad && !local_set.count(kf)) fixed_set.insert(kf);
    // The map's first keyframe anchors the gauge whenever it takes part.
    std::vector<KeyFrame*> free_keyframes, fixed(fixed_set.begin(), fixed_set.end());
    for (KeyFrame* kf : local) {
      if (kf == map.keyframe_origin())
        fixed.push_back(kf);
      else
        free_keyframes.push_back(kf);
    }
    // With nothing fixed (a young map), hold the oldest so the pose stays put.
    if (fixed.empty() && free_keyframes.size() > 2) {
      std::sort(free_keyframes.begin(), free_keyframes.end(),
                [](KeyFrame* a, KeyFrame* b) { return a->id < b->id; });
      fixed.assign(free_keyframes.begin(), free_keyframes.begin() + 1);
      free_keyframes.erase(free_keyframes.begin());
    }
    problem = Collect(free_keyframes, fixed, points, orb);
    generation = map.generation();
    metric = map.metric;
    report.keyframes = static_cast<int>(free_keyframes.size());
    report.fixed_keyframes = static_cast<int>(fixed.size());
    report.points = static_cast<int>(points.size());
    report.observations = static_cast<int>(problem.observations.size());
  }
  if (problem.observations.empty()) return report;
  if (metric) {
    // One fixed keyframe (a young map, whose keyframes all see each other) leaves the window
    // free to scale about it: measured heights would then set its scale from centimetres of
    // height change, so they join only a window that two or more fixed keyframes hold.
    AddTelemetryTerms(telemetry, report.fixed_keyframes >= 2, problem, report);
  }
  Solve(problem, camera, settings.max_iterations, abort, settings.max_seconds);
  std::lock_guard lock(map.mutex);
  if (map.generation() != generation) return report;
  report.outliers_removed = Apply(problem, map, camera, orb);
  report.applied = true;
  return report;
}

BaReport GlobalBundleAdjustment(Map& map, const Pinhole& camera, const OrbExtractor& orb,
                                int iterations, const TelemetryTerms& telemetry) {
  BaReport report;
  std::vector<KeyFrame*> keyframes = map.KeyFrames();
  if (keyframes.empty()) return report;
  std::vector<KeyFrame*> fixed{keyframes.front()};
  keyframes.erase(keyframes.begin());
  Problem problem = Collect(keyframes, fixed, map.Points(), orb);
  if (map.metric) AddTelemetryTerms(telemetry, true, problem, report);
  // Offline and bounded by its iterations; the time limit only guards against a runaway.
  constexpr double kMaxSolverS = 120;
  Solve(problem, camera, iterations, nullptr, kMaxSolverS);
  report.outliers_removed = Apply(problem, map, camera, orb);
  report.keyframes = static_cast<int>(keyframes.size());
  report.points = static_cast<int>(problem.points.size());
  report.observations = static_cast<int>(problem.observations.size());
  report.applied = true;
  return report;
}

}  // namespace amaius::slam
