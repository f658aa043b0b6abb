#include "core/coco_classes.h"

#include <algorithm>
#include <utility>

namespace amaius {

const std::vector<std::string>& CocoClassNames() {
  static const std::vector<std::string> kNames = {
      "person",        "bicycle",      "car",
      "motorcycle",     "airplane",    "bus",
      "train",         "truck",        "boat",
      "traffic light", "fire hydrant", "stop sign",
      "parking meter", "bench",        "bird",
      "cat",           "dog",          "horse",
      "sheep",         "cow",          "elephant",
      "bear",          "zebra",        "giraffe",
      "backpack",      "umbrella",     "handbag",
      "tie",           "suitcase",     "frisbee",
      "skis",          "snowboard",    "sports ball",
      "kite",          "baseball bat", "baseball glove",
      "skateboard",    "surfboard",    "tennis racket",
      "bottle",        "wine glass",   "cup",
      "fork",          "knife",        "spoon",
      "bowl",          "banana",       "apple",
      "sandwich",      "orange",       "broccoli",
      "carrot",        "hot dog",      "pizza",
      "donut",         "cake",         "chair",
      "couch",         "potted plant", "bed",
      "dining table",  "toilet",       "tv",
      "laptop",        "mouse",        "remote",
      "keyboard",      "cell phone",   "microwave",
      "oven",          "toaster",      "sink",
      "refrigerator",  "book",         "clock",
      "vase",          "scissors",     "teddy bear",
      "hair drier",    "toothbrush"};
  return kNames;
}

std::optional<int> CocoClassId(std::string_view name) {
  // Darknet's coco.names spells six classes differently.
  static const std::pair<std::string_view, std::string_view> kDarknetNames[] = {
      {"motorbike", "motorcycle"}, {"aeroplane", "airplane"},     {"sofa", "couch"},
      {"pottedplant", "potted plant"}, {"diningtable", "dining table"}, {"tvmonitor", "tv"}};
  for (const auto& [darknet, coco] : kDarknetNames) {
    if (name == darknet) name = coco;
  }
  const auto& names = CocoClassNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<int>(it - names.begin());
}

const std::vector<std::string>& DefaultObstacleClasses() {
  static const std::vector<std::string> kObstacles = {
      "bench", "chair", "couch",  "potted plant", "bed",      "dining table", "toilet",   "tv",
      "refrigerator", "oven", "sink", "suitcase", "backpack", "bicycle", "umbrella", "vase"};
  return kObstacles;
}

}  // namespace amaius
