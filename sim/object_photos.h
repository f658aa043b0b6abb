// Real photographs of object classes for the simulator's furniture: crops of the labelled boxes
// in shared data's detection sets, largest first.
#pragma once

#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/labelled_boxes.h"

namespace amaius {

class ObjectPhotos {
 public:
  // Reads every <detection_dir>/*/gt_boxes.csv; images load on first use.
  explicit ObjectPhotos(const std::filesystem::path& detection_dir);

  // Crop number k (wrapping) of the class, or an empty image when there is none.
  cv::Mat Crop(const std::string& class_name, size_t k) const;
  size_t CropCount(const std::string& class_name) const;
  // The largest box of the class in the photo with that file name, or an empty image.
  cv::Mat CropOf(const std::string& class_name, const std::string& image_name) const;

 private:
  struct Source {
    std::filesystem::path image;
    cv::Rect box_px;
  };
  static cv::Mat Load(const Source& source);

  std::map<std::string, std::vector<Source>> by_class_;
};

}  // namespace amaius
