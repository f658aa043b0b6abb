// Labelled boxes of real photos (the ground truth of shared data's detection sets):
// CSV "image,class,x,y,w,h[,...]" with a header row, class the COCO name or empty.
#pragma once

#include <filesystem>
#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

namespace amaius {

struct GroundTruthBox {
  std::string image;       // file name
  std::string class_name;  // COCO name, empty when the label has no COCO class
  cv::Rect2f box_px;
  bool difficult = false;  // the last column, when there are 12 (difficult or crowd)
};

// Throws std::runtime_error naming the file and line of the first malformed row.
std::vector<GroundTruthBox> ReadGroundTruthCsv(const std::filesystem::path& path);

}  // namespace amaius
