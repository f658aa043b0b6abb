// A Darknet YOLO detector (cfg + weights) run with OpenCV DNN: letterboxed or stretched input,
// confidence threshold, NMS per class or across classes, then the obstacle class filter.
#pragma once

#include <opencv2/dnn.hpp>
#include <set>
#include <vector>

#include "core/camera_profile.h"
#include "core/detection.h"
#include "core/frame.h"
#include "core/settings.h"
#include "detect/model_files.h"

namespace amaius {

struct YoloOptions {
  int input_width_px = 0;  // 0: the cfg's [net] size
  int input_height_px = 0;
  bool letterbox = true;
  float confidence_threshold = 0.25f;
  float nms_iou_threshold = 0.45f;
  bool nms_per_class = true;
  std::set<int> keep_class_ids;  // empty keeps every class

  // The settings' input size, else the camera's (when given), else the cfg's.
  static YoloOptions From(const DetectorSettings& settings, const CameraProfile* camera = nullptr);
};

class YoloDetector {
 public:
  // Throws std::runtime_error naming the files when they are unreadable, do not fit together
  // or OpenCV cannot load them.
  YoloDetector(const ModelFiles& model, const YoloOptions& options);

  // Detections in frame.bgr, in pixels of that image, best first.
  std::vector<Detection> Detect(const Frame& frame);
  std::vector<Detection> Detect(const cv::Mat& bgr) { return Detect(Frame{.bgr = bgr}); }

  cv::Size input_size() const { return input_size_; }

 private:
  YoloOptions options_;
  cv::Size input_size_;
  cv::dnn::Net net_;
  std::vector<std::string> output_names_;
  std::vector<cv::Mat> outputs_;
  cv::Mat canvas_;
};

}  // namespace amaius
