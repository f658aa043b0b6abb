#include "slam/pose_fit.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "slam/bundle_adjustment.h"

namespace amaius::slam {

bool FitPoseToMatches(const Pinhole& camera, const OrbExtractor& orb, TrackingFrame& frame) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  std::vector<size_t> index;
  for (size_t i = 0; i < frame.points.size(); ++i) {
    if (frame.points[i] == nullptr) continue;
    const Eigen::Vector3d& p = frame.points[i]->position_world;
    object.emplace_back(p.x(), p.y(), p.z());
    image.emplace_back(frame.features.points_px[i].x(), frame.features.points_px[i].y());
    index.push_back(i);
  }
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (object.size() < 15 ||
      !cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false, 300, 4.0, 0.99,
                          inliers, cv::SOLVEPNP_EPNP) ||
      inliers.size() < 15)
    return false;
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(R, rotation);
  cv::cv2eigen(tvec, translation);
  frame.cam_from_world.linear() = rotation;
  frame.cam_from_world.translation() = translation;
  std::vector<char> keep(frame.points.size(), 0);
  for (int k : inliers) keep[index[static_cast<size_t>(k)]] = 1;
  for (size_t i = 0; i < frame.points.size(); ++i)
    if (!keep[i]) frame.points[i] = nullptr;
  if (OptimizePose(camera, orb, frame) < 10) return false;
  DiscardOutliers(frame);
  return true;
}

int DiscardOutliers(TrackingFrame& frame) {
  int inliers = 0;
  for (size_t i = 0; i < frame.points.size(); ++i) {
    if (frame.points[i] == nullptr) continue;
    if (frame.outlier[i]) {
      frame.points[i] = nullptr;
      frame.outlier[i] = 0;
    } else if (!frame.points[i]->observations.empty()) {
      ++inliers;
    }
  }
  return inliers;
}

}  // namespace amaius::slam
