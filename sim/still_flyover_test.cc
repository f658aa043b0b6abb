#include "sim/still_flyover.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

cv::Mat Quadrants() {
  cv::Mat still(400, 600, CV_8UC3, cv::Scalar(255, 0, 0));
  still(cv::Rect(300, 200, 300, 200)).setTo(cv::Scalar(0, 0, 255));
  return still;
}

TEST(StillFlyover, FirstFrameShowsTheWholePhotoFitted) {
  const cv::Mat frame = StillFlyoverFrame(Quadrants(), 0.0, cv::Size(960, 720));
  ASSERT_EQ(frame.size(), cv::Size(960, 720));
  // 600x400 scaled by 1.6 is 960x640: bars of 40 px above and below.
  EXPECT_EQ(frame.at<cv::Vec3b>(10, 480), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(frame.at<cv::Vec3b>(100, 100), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(frame.at<cv::Vec3b>(600, 900), cv::Vec3b(0, 0, 255));
}

TEST(StillFlyover, LastFrameIsZoomedTowardsTheLowerRight) {
  const cv::Mat first = StillFlyoverFrame(Quadrants(), 0.0, cv::Size(960, 720));
  const cv::Mat last = StillFlyoverFrame(Quadrants(), 1.0, cv::Size(960, 720));
  const double red_first = cv::mean(first)[2];
  const double red_last = cv::mean(last)[2];
  EXPECT_GT(red_last, red_first);
}

}  // namespace
}  // namespace amaius
