// The real photographs the SLAM's feature tests run on.
#pragma once

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>

namespace amaius::slam::test_images {

// The first image of the Graffiti sequence, grey.
inline cv::Mat Graffiti() {
  cv::Mat image = cv::imread(std::string(AMAIUS_DATA_DIR) + "/geometry/homography/graf1.png",
                             cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(image.empty());
  return image;
}

}  // namespace amaius::slam::test_images
