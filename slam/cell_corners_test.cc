#include "slam/cell_corners.h"

#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgcodecs.hpp>

#include "slam/test_images.h"

namespace amaius::slam {
namespace {

using test_images::Graffiti;

TEST(CellCorners, BothSearchesFindTheSameCorners) {
  const cv::Mat sharp = Graffiti();
  cv::Mat faint;  // a third of the contrast: most cells lack strong corners
  sharp.convertTo(faint, CV_8U, 0.33, 80);
  for (const cv::Mat& image : {sharp, faint}) {
    const CellCorners whole = FindCellCorners(image, {}, false);
    const CellCorners weak_only = FindCellCorners(image, {}, true);
    EXPECT_GT(whole.weak_share, 0.0);
    EXPECT_LT(whole.weak_share, 1.0);
    EXPECT_EQ(whole.weak_share, weak_only.weak_share);
    ASSERT_EQ(whole.corners.size(), weak_only.corners.size());
    for (size_t i = 0; i < whole.corners.size(); ++i) {
      ASSERT_EQ(whole.corners[i].pt, weak_only.corners[i].pt) << i;
      ASSERT_EQ(whole.corners[i].response, weak_only.corners[i].response) << i;
    }
  }
  EXPECT_GT(FindCellCorners(faint, {}, false).weak_share,
            FindCellCorners(sharp, {}, false).weak_share);
}

TEST(CellCorners, ACellWithStrongCornersKeepsNoWeakOnes) {
  cv::Mat image;
  Graffiti().convertTo(image, CV_8U, 0.5, 60);
  const CellCornerSettings settings;
  const CellCorners found = FindCellCorners(image, settings, false);
  std::map<std::pair<int, int>, std::pair<int, int>> strong_weak;  // per cell
  for (const cv::KeyPoint& kp : found.corners) {
    auto& [strong, weak] = strong_weak[{static_cast<int>(kp.pt.y) / settings.cell_px,
                                        static_cast<int>(kp.pt.x) / settings.cell_px}];
    ++(kp.response >= settings.threshold ? strong : weak);
    EXPECT_GE(kp.response, settings.min_threshold);
  }
  int weak_cells = 0;
  for (const auto& [cell, counts] : strong_weak) {
    if (counts.first > 0) {
      EXPECT_EQ(counts.second, 0);
    }
    weak_cells += counts.first == 0;
  }
  EXPECT_GT(weak_cells, 0);  // low-contrast cells still have corners
}

}  // namespace
}  // namespace amaius::slam
