#include "slam/initializer.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "slam/two_view_geometry.h"

namespace amaius::slam {
namespace {

constexpr double kChi2OneDof = 3.841;  // 95 % for the point-to-line distance of F
constexpr double kChi2TwoDof = 5.991;  // 95 % for the transfer error of H, and the score cap

struct Model {
  cv::Mat matrix;  // 3x3 double
  std::vector<char> inlier;
  double score = 0;
};

std::vector<cv::Point2f> ToCv(const std::vector<Eigen::Vector2d>& points) {
  std::vector<cv::Point2f> out;
  out.reserve(points.size());
  for (const auto& p : points)
    out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return out;
}

Eigen::Matrix3d ToEigen(const cv::Mat& m) {
  Eigen::Matrix3d out;
  cv::cv2eigen(m, out);
  return out;
}

// ORB-SLAM's score: sum over both directions of (threshold - chi2) for the inliers.
Model ScoreHomography(const cv::Mat& H, const std::vector<Eigen::Vector2d>& px1,
                      const std::vector<Eigen::Vector2d>& px2) {
  Model model{H, std::vector<char>(px1.size(), 0), 0};
  if (H.empty()) return model;
  const Eigen::Matrix3d H21 = ToEigen(H), H12 = H21.inverse();
  for (size_t i = 0; i < px1.size(); ++i) {
    const Eigen::Vector2d in2 = (H21 * px1[i].homogeneous()).hnormalized();
    const Eigen::Vector2d in1 = (H12 * px2[i].homogeneous()).hnormalized();
    const double chi21 = (in2 - px2[i]).squaredNorm(), chi12 = (in1 - px1[i]).squaredNorm();
    if (chi21 > kChi2TwoDof || chi12 > kChi2TwoDof) continue;
    model.inlier[i] = 1;
    model.score += 2 * kChi2TwoDof - chi21 - chi12;
  }
  return model;
}

Model ScoreFundamental(const cv::Mat& F, const std::vector<Eigen::Vector2d>& px1,
                       const std::vector<Eigen::Vector2d>& px2) {
  Model model{F, std::vector<char>(px1.size(), 0), 0};
  if (F.empty()) return model;
  const Eigen::Matrix3d F21 = ToEigen(F);
  const Eigen::Matrix3d F12 = F21.transpose();
  for (size_t i = 0; i < px1.size(); ++i) {
    const double chi2_in2 = EpipolarDistance2(F21, px1[i], px2[i]);
    const double chi2_in1 = EpipolarDistance2(F12, px2[i], px1[i]);
    if (chi2_in2 > kChi2OneDof || chi2_in1 > kChi2OneDof) continue;
    model.inlier[i] = 1;
    model.score += 2 * kChi2TwoDof - chi2_in2 - chi2_in1;
  }
  return model;
}

struct Hypothesis {
  Eigen::Isometry3d cam2_from_cam1 = Eigen::Isometry3d::Identity();
  std::vector<std::optional<Eigen::Vector3d>> points;
  int good = 0;
  double parallax_deg = 0;
};

// Triangulates the inliers under one motion and counts the points that are in front of both
// cameras, reproject within 2 px (chi2 4 at sigma 1), with parallax.
Hypothesis CheckMotion(const Pinhole& camera, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                       const std::vector<Eigen::Vector2d>& px1,
                       const std::vector<Eigen::Vector2d>& px2, const std::vector<char>& inlier) {
  Hypothesis h;
  h.cam2_from_cam1.linear() = R;
  h.cam2_from_cam1.translation() = t.normalized();
  h.points.assign(px1.size(), std::nullopt);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d centre2 = h.cam2_from_cam1.inverse().translation();
  std::vector<double> parallax_cos;
  for (size_t i = 0; i < px1.size(); ++i) {
    if (!inlier[i]) continue;
    const auto point = Triangulate(camera, px1[i], px2[i], identity, h.cam2_from_cam1);
    if (!point || !point->allFinite()) continue;
    const Eigen::Vector3d ray1 = *point, ray2 = *point - centre2;
    const double cos_parallax = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
    const Eigen::Vector3d p2 = h.cam2_from_cam1 * *point;
    if ((point->z() <= 0 || p2.z() <= 0) && cos_parallax < 0.99998) continue;
    if ((camera.Project(*point) - px1[i]).squaredNorm() > 4) continue;
    if ((camera.Project(p2) - px2[i]).squaredNorm() > 4) continue;
    parallax_cos.push_back(cos_parallax);
    ++h.good;
    if (cos_parallax < 0.99998) h.points[i] = *point;
  }
  if (!parallax_cos.empty()) {
    // The 50th largest parallax (ORB-SLAM): robust to a few far-off points.
    std::sort(parallax_cos.begin(), parallax_cos.end());
    const double c = parallax_cos[std::min<size_t>(50, parallax_cos.size() - 1)];
    h.parallax_deg = std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI;
  }
  return h;
}

InitialisationOutcome Choose(std::vector<Hypothesis> hypotheses, int inliers,
                             const InitialiserSettings& settings, bool from_homography) {
  // ORB-SLAM's rule: nearly every inlier must triangulate well under the winning motion.
  InitialisationOutcome outcome;
  std::sort(hypotheses.begin(), hypotheses.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.good > b.good; });
  if (hypotheses.empty()) {
    outcome.reason = "no motion hypothesis";
    return outcome;
  }
  const Hypothesis& best = hypotheses.front();
  const int similar = static_cast<int>(
      std::count_if(hypotheses.begin(), hypotheses.end(),
                    [&](const Hypothesis& h) { return h.good > 0.7 * best.good; }));
  const int min_good = std::max(settings.min_triangulated, static_cast<int>(0.9 * inliers));
  int triangulated = 0;
  for (const auto& p : best.points) triangulated += p ? 1 : 0;
  if (best.good < min_good || triangulated < settings.min_triangulated) {
    outcome.reason = "too few triangulated points (" + std::to_string(triangulated) + ")";
  } else if (similar > 1) {
    outcome.reason = "no clear winner among the motions";
  } else if (best.parallax_deg < settings.min_parallax_deg) {
    outcome.reason = "too little parallax";
  } else {
    TwoViewReconstruction r;
    r.cam2_from_cam1 = best.cam2_from_cam1;
    r.points_cam1 = best.points;
    r.triangulated = triangulated;
    r.parallax_deg = best.parallax_deg;
    r.from_homography = from_homography;
    outcome.reconstruction = std::move(r);
  }
  return outcome;
}

}  // namespace

InitialisationOutcome ReconstructTwoViews(const Pinhole& camera,
                                          const std::vector<Eigen::Vector2d>& px1,
                                          const std::vector<Eigen::Vector2d>& px2,
                                          const InitialiserSettings& settings,
                                          const std::optional<RotationPrior>& rotation) {
  InitialisationOutcome outcome;
  if (static_cast<int>(px1.size()) < settings.min_matches) {
    outcome.reason = "too few matches";
    return outcome;
  }
  const std::vector<cv::Point2f> p1 = ToCv(px1), p2 = ToCv(px2);
  // The two models in parallel, as ORB-SLAM does; each on the same matches.
  auto homography = std::async(std::launch::async, [&] {
    cv::setRNGSeed(1);
    cv::Mat H = cv::findHomography(p1, p2, cv::RANSAC, std::sqrt(kChi2TwoDof), cv::noArray(),
                                   settings.ransac_iterations, 0.99);
    return ScoreHomography(H, px1, px2);
  });
  // The calibrated counterpart of F: the essential matrix by the five-point solver, far more
  // accurate than an eight-point F at the same noise; it is scored as F = K^-T E K^-1.
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat inlier_mask;
  cv::Mat E = cv::findEssentialMat(p1, p2, K, cv::RANSAC, 0.999, std::sqrt(kChi2OneDof),
                                   settings.ransac_iterations, inlier_mask);
  if (E.rows > 3) E = E.rowRange(0, 3).clone();
  cv::Mat F;
  if (!E.empty()) {
    // RANSAC keeps a minimal sample's model; refit F to all its inliers (normalised eight
    // points, least squares) and project back onto the essential manifold.
    std::vector<cv::Point2f> q1, q2;
    for (int i = 0; i < inlier_mask.rows; ++i)
      if (inlier_mask.at<uint8_t>(i))
        q1.push_back(p1[static_cast<size_t>(i)]), q2.push_back(p2[static_cast<size_t>(i)]);
    const cv::Mat refit =
        q1.size() >= 8 ? cv::findFundamentalMat(q1, q2, cv::FM_8POINT) : cv::Mat();
    if (refit.rows == 3) {
      const cv::Mat E_refit = cv::Mat(K.t()) * refit * cv::Mat(K);
      cv::SVD svd(E_refit);
      E = svd.u * cv::Mat::diag(cv::Mat(cv::Vec3d(1, 1, 0))) * svd.vt;
    }
    F = cv::Mat(K.inv().t()) * E * cv::Mat(K.inv());
  }
  const Model fundamental = ScoreFundamental(F, px1, px2);
  const Model homography_model = homography.get();
  const double total = homography_model.score + fundamental.score;
  outcome.homography_score_ratio = total > 0 ? homography_model.score / total : 0;
  if (total <= 0) {
    outcome.reason = "no model fits";
    return outcome;
  }
  std::vector<Hypothesis> hypotheses;
  const bool use_homography = outcome.homography_score_ratio > settings.homography_ratio;
  const Model& model = use_homography ? homography_model : fundamental;
  const int inliers = static_cast<int>(std::count(model.inlier.begin(), model.inlier.end(), 1));
  if (use_homography) {
    std::vector<cv::Mat> rotations, translations, normals;
    cv::decomposeHomographyMat(model.matrix, K, rotations, translations, normals);
    for (size_t i = 0; i < rotations.size(); ++i) {
      Eigen::Vector3d t;
      cv::cv2eigen(translations[i], t);
      if (t.norm() < 1e-9) continue;
      hypotheses.push_back(CheckMotion(camera, ToEigen(rotations[i]), t, px1, px2, model.inlier));
    }
  } else {
    cv::Mat R1, R2, t;
    cv::decomposeEssentialMat(E, R1, R2, t);
    Eigen::Vector3d te;
    cv::cv2eigen(t, te);
    for (const cv::Mat& R : {R1, R2})
      for (double sign : {1.0, -1.0})
        hypotheses.push_back(CheckMotion(camera, ToEigen(R), sign * te, px1, px2, model.inlier));
  }
  if (rotation) {
    const auto disagrees = [&](const Hypothesis& h) {
      const Eigen::AngleAxisd difference(h.cam2_from_cam1.linear() *
                                         rotation->cam2_from_cam1.transpose());
      return difference.angle() * 180 / M_PI > rotation->tolerance_deg;
    };
    if (std::erase_if(hypotheses, disagrees) > 0 && hypotheses.empty()) {
      outcome.reason = std::string(use_homography ? "homography: " : "fundamental: ") +
                       "no motion agrees with the attitude";
      return outcome;
    }
  }
  InitialisationOutcome chosen = Choose(std::move(hypotheses), inliers, settings, use_homography);
  chosen.homography_score_ratio = outcome.homography_score_ratio;
  if (!chosen.reconstruction)
    chosen.reason = std::string(use_homography ? "homography: " : "fundamental: ") + chosen.reason;
  return chosen;
}

}  // namespace amaius::slam
