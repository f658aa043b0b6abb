#include "sim/rasterizer.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/distorted_camera.h"
#include "sim/image_effects.h"

namespace amaius {
namespace {

// A white square on black, as a one-quad mesh facing the camera at depth z.
Mesh Square(double centre_x, double centre_y, double z, double half, const cv::Vec3b& colour) {
  Mesh mesh;
  mesh.materials.push_back(MakeMaterial(cv::Mat(16, 16, CV_8UC3, cv::Scalar(colour)), false, 100, 1.f));
  mesh.AddQuad({centre_x - half, centre_y - half, z}, {centre_x + half, centre_y - half, z},
               {centre_x + half, centre_y + half, z}, {centre_x - half, centre_y + half, z}, {0, 0},
               {1, 1}, 0, 1.f);
  return mesh;
}

cv::Point2d Centroid(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(gray, false);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

const PinholeCanvas kCanvas{{640, 480}, 500, 510, 319.3, 241.7};

TEST(Rasterizer, ASquareCoversExactlyThePixelCentresInsideItsProjection) {
  Rasterizer rasterizer(kCanvas);
  cv::Mat bgr, depth;
  // Camera at the origin looking along +z (cam_from_world = identity).
  rasterizer.Render(Square(0.31, -0.17, 3.0, 0.05, {255, 255, 255}), Eigen::Isometry3d::Identity(),
                    bgr, depth);
  // The pinhole projection of the edges, in pixels (none falls near a pixel centre).
  const double left = 500 * 0.26 / 3.0 + 319.3, right = 500 * 0.36 / 3.0 + 319.3;
  const double top = 510 * -0.22 / 3.0 + 241.7, bottom = 510 * -0.12 / 3.0 + 241.7;
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  const cv::Rect lit = cv::boundingRect(gray);
  EXPECT_EQ(lit.x, static_cast<int>(std::ceil(left)));
  EXPECT_EQ(lit.x + lit.width - 1, static_cast<int>(std::floor(right)));
  EXPECT_EQ(lit.y, static_cast<int>(std::ceil(top)));
  EXPECT_EQ(lit.y + lit.height - 1, static_cast<int>(std::floor(bottom)));
  EXPECT_EQ(cv::countNonZero(gray), lit.area());
  EXPECT_NEAR(depth.at<float>(lit.y + 2, lit.x + 2), 3.0f, 1e-5f);
  EXPECT_EQ(depth.at<float>(0, 0), 0.f);
}

TEST(Rasterizer, TheZBufferHidesWhatIsBehind) {
  Mesh mesh = Square(0, 0, 2.0, 0.2, {0, 0, 255});          // red, near
  const Mesh far = Square(0, 0, 4.0, 1.0, {255, 0, 0});     // blue, far and larger
  mesh.materials.push_back(far.materials[0]);
  for (Triangle t : far.triangles) {
    t.material = 1;
    mesh.triangles.push_back(t);
  }
  Rasterizer rasterizer(kCanvas);
  cv::Mat bgr, depth;
  rasterizer.Render(mesh, Eigen::Isometry3d::Identity(), bgr, depth);
  EXPECT_EQ(bgr.at<cv::Vec3b>(242, 319), cv::Vec3b(0, 0, 255));  // the near square in front
  EXPECT_EQ(bgr.at<cv::Vec3b>(242, 319 + 80), cv::Vec3b(255, 0, 0));  // the far one around it
  EXPECT_NEAR(depth.at<float>(242, 319), 2.0f, 1e-5f);
  // Drawn in the other order, the result is the same.
  std::reverse(mesh.triangles.begin(), mesh.triangles.end());
  cv::Mat again;
  rasterizer.Render(mesh, Eigen::Isometry3d::Identity(), again, depth);
  EXPECT_EQ(cv::norm(bgr, again, cv::NORM_INF), 0.0);
}

TEST(Rasterizer, TextureMappingIsPerspectiveCorrect) {
  // A floor-like quad receding in depth, its texture two halves: black (near) and white (far).
  Mesh mesh;
  cv::Mat halves(2, 1, CV_8UC3);
  halves.at<cv::Vec3b>(0) = {0, 0, 0};
  halves.at<cv::Vec3b>(1) = {255, 255, 255};
  mesh.materials.push_back(MakeMaterial(halves, false, 1, 1.f));
  mesh.materials[0].mips.resize(1);
  // y = 1 m below the camera, z from 1 to 9 m; the texture's middle is at z = 5.
  mesh.AddQuad({-1, 1, 1}, {1, 1, 1}, {1, 1, 9}, {-1, 1, 9}, {0, 0}, {1, 1}, 0, 1.f);
  Rasterizer rasterizer(kCanvas);
  cv::Mat bgr, depth;
  rasterizer.Render(mesh, Eigen::Isometry3d::Identity(), bgr, depth);
  // z = 5 projects to v = 241.7 + 510 / 5; affine (wrong) mapping would put the edge at the
  // screen midpoint of z = 1 and z = 9, v = 241.7 + 510 * (1 + 1/9) / 2.
  const double edge_v = 241.7 + 510.0 / 5.0;
  EXPECT_EQ(bgr.at<cv::Vec3b>(static_cast<int>(edge_v) - 2, 319)[0], 255);
  EXPECT_EQ(bgr.at<cv::Vec3b>(static_cast<int>(edge_v) + 3, 319)[0], 0);
}

TEST(Rasterizer, ClipsTrianglesCrossingTheNearPlane) {
  Mesh mesh;
  mesh.materials.push_back(MakeMaterial(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(200)), true, 10, 1.f));
  mesh.AddQuad({-5, 1, -2}, {5, 1, -2}, {5, 1, 10}, {-5, 1, 10}, {0, 0}, {1, 1}, 0, 1.f);
  Rasterizer rasterizer(kCanvas);
  cv::Mat bgr, depth;
  rasterizer.Render(mesh, Eigen::Isometry3d::Identity(), bgr, depth);
  EXPECT_EQ(bgr.at<cv::Vec3b>(479, 320), cv::Vec3b(200, 200, 200));  // floor right under us
  EXPECT_EQ(bgr.at<cv::Vec3b>(100, 320), cv::Vec3b(0, 0, 0));        // sky above the horizon
}

CameraProfile Tello() {
  CameraProfile profile;
  profile.width_px = 960;
  profile.height_px = 720;
  profile.fx = 921.170702, profile.fy = 919.018377, profile.cx = 459.904354, profile.cy = 351.238301;
  profile.distortion = {-0.033458, 0.105152, 0.001256, -0.006647, 0};
  return profile;
}

TEST(DistortedCamera, SamplesTheCanvasWhereProjectPointsPutsThePoint) {
  const CameraProfile profile = Tello();
  const DistortedCamera camera(profile);
  ASSERT_TRUE(camera.distorted());
  const PinholeCanvas& canvas = camera.canvas();
  for (const cv::Point3d point : {cv::Point3d(0.9, 0.6, 2.0), cv::Point3d(-1.0, -0.8, 2.5),
                                  cv::Point3d(0.05, 0.02, 3.0), cv::Point3d(-0.5, 0.35, 1.6)}) {
    std::vector<cv::Point2d> distorted;
    cv::projectPoints(std::vector<cv::Point3d>{point}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                      profile.K(), profile.DistortionCoefficients(), distorted);
    const cv::Point2d sampled = camera.CanvasPointOf(distorted[0]);
    EXPECT_NEAR(sampled.x, canvas.fx * point.x / point.z + canvas.cx, 0.01) << point;
    EXPECT_NEAR(sampled.y, canvas.fy * point.y / point.z + canvas.cy, 0.01) << point;
  }
}

TEST(DistortedCamera, RenderedMarkersSitAtTheirDistortedProjection) {
  const CameraProfile profile = Tello();
  const DistortedCamera camera(profile);
  Rasterizer rasterizer(camera.canvas());
  const cv::Point3d point(0.9, 0.6, 2.0);  // near the corner, where distortion is largest
  cv::Mat canvas_bgr, depth, bgr;
  rasterizer.Render(Square(point.x, point.y, point.z, 0.02, {255, 255, 255}),
                    Eigen::Isometry3d::Identity(), canvas_bgr, depth);
  camera.Distort(canvas_bgr, bgr);
  EXPECT_EQ(bgr.size(), cv::Size(960, 720));
  std::vector<cv::Point2d> expected;
  cv::projectPoints(std::vector<cv::Point3d>{point}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    profile.K(), profile.DistortionCoefficients(), expected);
  const cv::Point2d centre = Centroid(bgr);
  // A binary square of ~18 px: its centroid is good to half a pixel.
  EXPECT_NEAR(centre.x, expected[0].x, 0.5);
  EXPECT_NEAR(centre.y, expected[0].y, 0.5);
  // Without the distortion the marker would be more than a pixel away.
  EXPECT_GT(std::abs(centre.y - (profile.fy * point.y / point.z + profile.cy)), 1.0);
}

TEST(ImageEffects, AreTheSameForTheSameSeed) {
  const cv::Mat scene(120, 160, CV_8UC3, cv::Scalar(100, 150, 200));
  cv::Mat a = scene.clone(), b = scene.clone(), c = scene.clone();
  ImageEffects first(scene.size(), {}, 3), second(scene.size(), {}, 3), other(scene.size(), {}, 4);
  first.Apply(1.0, {4, 0}, a);
  second.Apply(1.0, {4, 0}, b);
  other.Apply(1.0, {4, 0}, c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  // Vignetting darkens the corners.
  EXPECT_LT(cv::mean(a(cv::Rect(0, 0, 10, 10)))[2], cv::mean(a(cv::Rect(75, 55, 10, 10)))[2]);
}

}  // namespace
}  // namespace amaius
