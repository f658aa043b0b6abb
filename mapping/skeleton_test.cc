#include "mapping/skeleton.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace amaius {
namespace {

constexpr double kCellM = 0.05;

cv::Mat1f ClearanceM(const cv::Mat1b& free) {
  cv::Mat distance;
  cv::distanceTransform(free, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return distance * kCellM;
}

// Axis cells within radius cells of (x, y).
int AxisNear(const cv::Mat1b& axis, int x, int y, int radius) {
  int count = 0;
  for (int v = y - radius; v <= y + radius; ++v)
    for (int u = x - radius; u <= x + radius; ++u)
      if (u >= 0 && v >= 0 && u < axis.cols && v < axis.rows && axis(v, u)) ++count;
  return count;
}

TEST(Skeleton, OfABarIsItsMiddleLine) {
  cv::Mat1b bar = cv::Mat1b::zeros(20, 60);
  bar(cv::Rect(5, 6, 50, 9)) = 255;
  const cv::Mat1b axis = Skeleton(bar);
  EXPECT_GT(cv::countNonZero(axis), 35);
  EXPECT_LT(cv::countNonZero(axis), 55);
  for (int x = 15; x < 45; ++x) EXPECT_EQ(axis(10, x), 255) << x;
}

TEST(Skeleton, ARoomsSpursIntoItsCornersArePrunedItsMiddleLineKept) {
  // A room 3 x 2 m, its walls as a map has them: ragged, a bump every 20 cm. Its medial axis is
  // the line along its middle and spurs from its ends into the corners.
  cv::Mat1b room = cv::Mat1b::zeros(50, 70);
  room(cv::Rect(5, 5, 60, 40)) = 255;
  for (int x = 5; x < 65; x += 4) {
    room(5, x) = room(44, x + 2) = 0;
    if (x % 8 == 1) room(6, x) = room(43, x + 2) = 0;
  }
  for (int y = 5; y < 45; y += 4) {
    room(y, 5) = room(y + 2, 64) = 0;
    if (y % 8 == 1) room(y, 6) = room(y + 2, 63) = 0;
  }
  cv::Mat1b axis = Skeleton(room);
  const int corners[4][2] = {{6, 6}, {63, 6}, {6, 43}, {63, 43}};
  int spurs = 0;
  for (const auto& c : corners) spurs += AxisNear(axis, c[0], c[1], 6) > 0 ? 1 : 0;
  ASSERT_GE(spurs, 2);
  PruneSpurs(axis, ClearanceM(room), kCellM, 0.3);
  for (const auto& c : corners) EXPECT_EQ(AxisNear(axis, c[0], c[1], 12), 0) << c[0] << "," << c[1];
  for (int x = 25; x < 45; ++x) EXPECT_EQ(axis(25, x), 255) << x;
}

TEST(Skeleton, ADeadEndCorridorIsKeptToItsEnd) {
  // A room 2 x 2 m, and off its east wall a corridor 1 m wide and 3 m long that ends in a wall.
  cv::Mat1b plan = cv::Mat1b::zeros(50, 110);
  plan(cv::Rect(5, 5, 40, 40)) = 255;
  plan(cv::Rect(45, 15, 60, 20)) = 255;
  cv::Mat1b axis = Skeleton(plan);
  PruneSpurs(axis, ClearanceM(plan), kCellM, 0.3);
  // Its middle line stays from the room to half its width before its end, the spurs into its
  // two end corners go.
  for (int x = 50; x < 92; ++x) EXPECT_TRUE(axis(24, x) || axis(25, x)) << x;
  EXPECT_EQ(AxisNear(axis, 103, 16, 4), 0);
  EXPECT_EQ(AxisNear(axis, 103, 33, 4), 0);
}

}  // namespace
}  // namespace amaius
