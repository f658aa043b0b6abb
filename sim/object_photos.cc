#include "sim/object_photos.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

namespace amaius {

ObjectPhotos::ObjectPhotos(const std::filesystem::path& detection_dir) {
  std::error_code error;
  std::vector<std::filesystem::path> sets;  // sorted, so that crop k is the same everywhere
  for (const auto& entry : std::filesystem::directory_iterator(detection_dir, error))
    sets.push_back(entry.path());
  std::sort(sets.begin(), sets.end());
  for (const std::filesystem::path& set : sets) {
    const auto csv = set / "gt_boxes.csv";
    if (!std::filesystem::exists(csv)) continue;
    for (const GroundTruthBox& box : ReadGroundTruthCsv(csv)) {
      // Tiny or partly hidden objects make poor textures; the largest come first below.
      if (box.class_name.empty() || box.difficult || box.box_px.width < 24 || box.box_px.height < 24) {
        continue;
      }
      by_class_[box.class_name].push_back({set / "images" / box.image, cv::Rect(box.box_px)});
    }
  }
  for (auto& [name, sources] : by_class_) {
    std::stable_sort(sources.begin(), sources.end(), [](const Source& a, const Source& b) {
      return a.box_px.area() > b.box_px.area();
    });
  }
}

size_t ObjectPhotos::CropCount(const std::string& class_name) const {
  const auto it = by_class_.find(class_name);
  return it == by_class_.end() ? 0 : it->second.size();
}

cv::Mat ObjectPhotos::Crop(const std::string& class_name, size_t k) const {
  const auto it = by_class_.find(class_name);
  if (it == by_class_.end() || it->second.empty()) return {};
  return Load(it->second[k % it->second.size()]);
}

cv::Mat ObjectPhotos::CropOf(const std::string& class_name, const std::string& image_name) const {
  const auto it = by_class_.find(class_name);
  if (it == by_class_.end()) return {};
  for (const Source& source : it->second) {  // largest first
    if (source.image.filename() == image_name) return Load(source);
  }
  return {};
}

cv::Mat ObjectPhotos::Load(const Source& source) {
  const cv::Mat image = cv::imread(source.image.string());
  if (image.empty()) return {};
  return image(source.box_px & cv::Rect(0, 0, image.cols, image.rows)).clone();
}

}  // namespace amaius
