// Rendered frames must be usable for SLAM: ORB features match between frames and the matches
// agree with the true camera motion.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/settings.h"
#include "sim/distorted_camera.h"
#include "sim/image_effects.h"
#include "sim/rasterizer.h"
#include "sim/scene_mesh.h"

namespace amaius {
namespace {

struct Rendered {
  cv::Mat gray;
  Eigen::Isometry3d world_from_cam;
};

class RenderedScene {
 public:
  explicit RenderedScene(const std::string& name)
      : scene_(LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/" + name + ".yaml")),
        mesh_(BuildSceneMesh(scene_, ObjectPhotos(DataDir() / "detection"))),
        profile_(LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()))),
        camera_(profile_),
        rasterizer_(camera_.canvas()),
        effects_({profile_.width_px, profile_.height_px}, {}, 5),
        flight_(scene_.flight, scene_.wobble, 5) {}

  Rendered At(double t_s) {
    Rendered frame;
    frame.world_from_cam = flight_.At(t_s).world_from_body * profile_.body_from_cam;
    cv::Mat canvas, depth, bgr;
    rasterizer_.Render(mesh_, frame.world_from_cam.inverse(), canvas, depth);
    camera_.Distort(canvas, bgr);
    effects_.Apply(t_s, {0, 0}, bgr);
    cv::cvtColor(bgr, frame.gray, cv::COLOR_BGR2GRAY);
    return frame;
  }
  const CameraProfile& profile() const { return profile_; }
  double duration_s() const { return flight_.duration_s(); }

 private:
  Scene scene_;
  Mesh mesh_;
  CameraProfile profile_;
  DistortedCamera camera_;
  Rasterizer rasterizer_;
  ImageEffects effects_;
  Flight flight_;
};

struct MatchQuality {
  size_t matches = 0;
  double inlier_ratio = 0;
};

// Matches ORB features between a and b and checks each against the true essential matrix: an
// inlier's Sampson distance passes ORB-SLAM's chi-square gate (95 %, 1 dof: 3.84 sigma^2) for a
// keypoint sigma of 1.2^level pixels.
MatchQuality MatchAgainstTruth(const Rendered& a, const Rendered& b, const CameraProfile& profile) {
  cv::Ptr<cv::ORB> orb = cv::ORB::create(1500);
  std::vector<cv::KeyPoint> keys_a, keys_b;
  cv::Mat descriptors_a, descriptors_b;
  orb->detectAndCompute(a.gray, cv::noArray(), keys_a, descriptors_a);
  orb->detectAndCompute(b.gray, cv::noArray(), keys_b, descriptors_b);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_HAMMING).knnMatch(descriptors_a, descriptors_b, knn, 2);
  std::vector<cv::Point2f> points_a, points_b;
  std::vector<double> sigma_px;
  for (const auto& pair : knn) {
    if (pair.size() == 2 && pair[0].distance < 0.8f * pair[1].distance && pair[0].distance < 64) {
      const cv::KeyPoint& key = keys_a[static_cast<size_t>(pair[0].queryIdx)];
      points_a.push_back(key.pt);
      points_b.push_back(keys_b[static_cast<size_t>(pair[0].trainIdx)].pt);
      sigma_px.push_back(std::pow(1.2, key.octave));
    }
  }
  MatchQuality quality;
  quality.matches = points_a.size();
  if (points_a.empty()) return quality;
  std::vector<cv::Point2f> normal_a, normal_b;
  cv::undistortPoints(points_a, normal_a, profile.K(), profile.DistortionCoefficients());
  cv::undistortPoints(points_b, normal_b, profile.K(), profile.DistortionCoefficients());
  const Eigen::Isometry3d b_from_a = b.world_from_cam.inverse() * a.world_from_cam;
  const Eigen::Vector3d t = b_from_a.translation();
  Eigen::Matrix3d t_cross;
  t_cross << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d essential = t_cross * b_from_a.linear();
  size_t inliers = 0;
  const double focal = profile.fx;
  for (size_t i = 0; i < normal_a.size(); ++i) {
    const Eigen::Vector3d x1(normal_a[i].x, normal_a[i].y, 1), x2(normal_b[i].x, normal_b[i].y, 1);
    const Eigen::Vector3d Ex1 = essential * x1, Etx2 = essential.transpose() * x2;
    const double numerator = x2.dot(Ex1);
    const double sampson = numerator * numerator /
                           (Ex1.head<2>().squaredNorm() + Etx2.head<2>().squaredNorm());
    if (std::sqrt(sampson) * focal < std::sqrt(3.84) * sigma_px[i]) ++inliers;
  }
  quality.inlier_ratio = static_cast<double>(inliers) / static_cast<double>(normal_a.size());
  return quality;
}

TEST(RenderedFeatures, OrbMatchesAgreeWithTheTrueMotionInEveryScene) {
  for (const char* name : {"office_corridor", "lab_room", "narrow_passage"}) {
    RenderedScene scene(name);
    for (double t_s : {3.0, scene.duration_s() * 0.4, scene.duration_s() * 0.7}) {
      const Rendered a = scene.At(t_s);
      for (int frames_apart : {1, 5}) {
        const Rendered b = scene.At(t_s + frames_apart / 30.0);
        const MatchQuality quality = MatchAgainstTruth(a, b, scene.profile());
        std::printf("%s t=%.1f s, %d frame(s) apart: %zu matches, %.1f %% inliers\n", name, t_s,
                    frames_apart, quality.matches, 100 * quality.inlier_ratio);
        // Rooms have texture-poor views too (a soft poster on a cork wall gives about 100);
        // what must hold everywhere is that the matches agree with the true motion.
        EXPECT_GT(quality.matches, 80u) << name << " at " << t_s << " s";
        EXPECT_GE(quality.inlier_ratio, 0.8) << name << " at " << t_s << " s";
      }
    }
  }
}

}  // namespace
}  // namespace amaius
