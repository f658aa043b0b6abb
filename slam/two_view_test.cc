#include <gtest/gtest.h>

#include <random>

#include "slam/initializer.h"
#include "slam/two_view_geometry.h"

namespace amaius::slam {
namespace {

const Pinhole kCamera{500, 500, 320, 240, {0, 0}, {640, 480}};

Eigen::Isometry3d Pose(double yaw_rad, const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = t;
  return pose;
}

// Random points in front of the first camera, seen by both.
struct Scene {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> px1, px2;
};

Scene MakeScene(const Eigen::Isometry3d& cam2_from_cam1, double noise_px, bool planar) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5), depth(3, 6);
  std::normal_distribution<double> noise(0, noise_px);
  Scene scene;
  while (scene.points.size() < 300) {
    const Eigen::Vector3d p(u(rng), u(rng), planar ? 4.0 : depth(rng));
    const Eigen::Vector3d p2 = cam2_from_cam1 * p;
    const Eigen::Vector2d x1 = kCamera.Project(p), x2 = kCamera.Project(p2);
    if (!kCamera.InImage(x1) || !kCamera.InImage(x2)) continue;
    scene.points.push_back(p);
    scene.px1.push_back(x1 + Eigen::Vector2d(noise(rng), noise(rng)));
    scene.px2.push_back(x2 + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  return scene;
}

TEST(Triangulate, RecoversAPoint) {
  const Eigen::Isometry3d cam1 = Eigen::Isometry3d::Identity(), cam2 = Pose(0.1, {-0.5, 0, 0});
  const Eigen::Vector3d point(0.3, -0.2, 4);
  const auto found =
      Triangulate(kCamera, kCamera.Project(point), kCamera.Project(cam2 * point), cam1, cam2);
  ASSERT_TRUE(found);
  EXPECT_LT((*found - point).norm(), 1e-6);
}

TEST(FundamentalFromPoses, TrueMatchesLieOnTheirEpipolarLines) {
  const Eigen::Isometry3d cam2 = Pose(0.05, {-0.3, 0.1, 0.05});
  const Eigen::Matrix3d F = FundamentalFromPoses(kCamera, Eigen::Isometry3d::Identity(), cam2);
  const Scene scene = MakeScene(cam2, 0, false);
  for (size_t i = 0; i < 20; ++i)
    EXPECT_LT(EpipolarDistance2(F, scene.px1[i], scene.px2[i]), 1e-12);
  EXPECT_GT(EpipolarDistance2(F, scene.px1[0], scene.px2[0] + Eigen::Vector2d(0, 5)), 1);
}

TEST(Initialiser, RecoversMotionFromAGeneralScene) {
  const Eigen::Isometry3d truth = Pose(0.08, {-0.4, 0.05, 0.1});
  const Scene scene = MakeScene(truth, 0.5, false);
  const InitialisationOutcome outcome = ReconstructTwoViews(kCamera, scene.px1, scene.px2, {});
  ASSERT_TRUE(outcome.reconstruction) << outcome.reason;
  EXPECT_FALSE(outcome.reconstruction->from_homography);
  const Eigen::Isometry3d& found = outcome.reconstruction->cam2_from_cam1;
  EXPECT_LT(Eigen::AngleAxisd(found.linear() * truth.linear().transpose()).angle(), 0.01);
  EXPECT_GT(found.translation().normalized().dot(truth.translation().normalized()), 0.99);
  EXPECT_GT(outcome.reconstruction->triangulated, 250);
  // Points come up to the scale of the translation (|t| = 1 for a true |t| of 0.42).
  const double scale = truth.translation().norm();
  int close = 0;
  for (size_t i = 0; i < scene.points.size(); ++i)
    if (const auto& p = outcome.reconstruction->points_cam1[i];
        p && (*p * scale - scene.points[i]).norm() < 0.1 * scene.points[i].z())
      ++close;
  EXPECT_GT(close, 200);
}

// A plane has two motions that explain it equally well; the homography is chosen, and the
// initialiser either finds the true one or refuses, never the other.
TEST(Initialiser, ChoosesTheHomographyForAPlaneAndNeverAWrongMotion) {
  for (const Eigen::Isometry3d& truth :
       {Pose(0.05, {-0.5, 0.0, 0.1}), Pose(-0.1, {0.6, 0.1, -0.2}), Pose(0.02, {0.1, -0.5, 0.1})}) {
    const Scene scene = MakeScene(truth, 0.5, true);
    const InitialisationOutcome outcome = ReconstructTwoViews(kCamera, scene.px1, scene.px2, {});
    EXPECT_GT(outcome.homography_score_ratio, 0.45);
    if (!outcome.reconstruction) {
      EXPECT_EQ(outcome.reason, "homography: no clear winner among the motions");
      continue;
    }
    EXPECT_TRUE(outcome.reconstruction->from_homography);
    EXPECT_GT(outcome.reconstruction->cam2_from_cam1.translation().normalized().dot(
                  truth.translation().normalized()),
              0.98);
  }
}

// The attitude's rotation between the views picks the true one of a plane's two motions,
// and a rotation no motion agrees with gets none.
TEST(Initialiser, TheAttitudeTellsAPlanesTwoMotionsApart) {
  int refused_without = 0;
  for (const Eigen::Isometry3d& truth :
       {Pose(0.05, {-0.5, 0.0, 0.1}), Pose(-0.1, {0.6, 0.1, -0.2}), Pose(0.02, {0.1, -0.5, 0.1})}) {
    const Scene scene = MakeScene(truth, 0.5, true);
    refused_without +=
        ReconstructTwoViews(kCamera, scene.px1, scene.px2, {}).reconstruction ? 0 : 1;
    const InitialisationOutcome outcome =
        ReconstructTwoViews(kCamera, scene.px1, scene.px2, {}, RotationPrior{truth.linear()});
    ASSERT_TRUE(outcome.reconstruction) << outcome.reason;
    EXPECT_LT(Eigen::AngleAxisd(outcome.reconstruction->cam2_from_cam1.linear() *
                                truth.linear().transpose())
                  .angle(),
              0.01);
    EXPECT_GT(outcome.reconstruction->cam2_from_cam1.translation().normalized().dot(
                  truth.translation().normalized()),
              0.98);
    const InitialisationOutcome turned = ReconstructTwoViews(
        kCamera, scene.px1, scene.px2, {},
        RotationPrior{Pose(0.3, Eigen::Vector3d::Zero()).linear() * truth.linear()});
    EXPECT_FALSE(turned.reconstruction);
    EXPECT_EQ(turned.reason, "homography: no motion agrees with the attitude");
  }
  EXPECT_GT(refused_without, 0);  // what the attitude adds
}

TEST(Initialiser, RefusesACameraThatDoesNotMove) {
  const Scene scene = MakeScene(Eigen::Isometry3d::Identity(), 0.5, false);
  const InitialisationOutcome outcome = ReconstructTwoViews(kCamera, scene.px1, scene.px2, {});
  EXPECT_FALSE(outcome.reconstruction);
  EXPECT_FALSE(outcome.reason.empty());
}

TEST(Initialiser, RefusesAPureRotation) {
  const Scene scene = MakeScene(Pose(0.1, Eigen::Vector3d::Zero()), 0.5, false);
  EXPECT_FALSE(ReconstructTwoViews(kCamera, scene.px1, scene.px2, {}).reconstruction);
}

TEST(Initialiser, RefusesTooFewMatches) {
  Scene scene = MakeScene(Pose(0.08, {-0.4, 0, 0}), 0.5, false);
  scene.px1.resize(50);
  scene.px2.resize(50);
  EXPECT_EQ(ReconstructTwoViews(kCamera, scene.px1, scene.px2, {}).reason, "too few matches");
}

}  // namespace
}  // namespace amaius::slam
