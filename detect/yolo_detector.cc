#include "detect/yolo_detector.h"

#include <fmt/format.h>

#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "core/coco_classes.h"
#include "detect/darknet_cfg.h"

namespace amaius {
namespace {

// Greedy NMS over the candidates at indices; returns the survivors.
std::vector<int> Suppress(const std::vector<cv::Rect2d>& boxes, const std::vector<float>& scores,
                          const std::vector<int>& indices, float iou_threshold) {
  std::vector<cv::Rect2d> subset_boxes;
  std::vector<float> subset_scores;
  for (int i : indices) {
    subset_boxes.push_back(boxes[static_cast<size_t>(i)]);
    subset_scores.push_back(scores[static_cast<size_t>(i)]);
  }
  std::vector<int> kept;
  cv::dnn::NMSBoxes(subset_boxes, subset_scores, 0.f, iou_threshold, kept);
  for (int& k : kept) k = indices[static_cast<size_t>(k)];
  return kept;
}

}  // namespace

YoloOptions YoloOptions::From(const DetectorSettings& settings, const CameraProfile* camera) {
  YoloOptions options;
  options.input_width_px = settings.input_width_px;
  options.input_height_px = settings.input_height_px;
  if (camera && options.input_width_px == 0 && options.input_height_px == 0) {
    options.input_width_px = camera->detector_input_width_px;
    options.input_height_px = camera->detector_input_height_px;
  }
  options.letterbox = settings.letterbox;
  options.confidence_threshold = static_cast<float>(settings.confidence_threshold);
  options.nms_iou_threshold = static_cast<float>(settings.nms_iou_threshold);
  options.nms_per_class = settings.nms_per_class;
  for (const auto& name : settings.obstacle_classes) {
    if (auto id = CocoClassId(name)) options.keep_class_ids.insert(*id);
  }
  return options;
}

YoloDetector::YoloDetector(const ModelFiles& model, const YoloOptions& options)
    : options_(options) {
  const DarknetCfg cfg = ReadDarknetCfg(model.cfg);
  CheckDarknetWeights(cfg, model.weights);
  const cv::Size native = cfg.input_size;
  input_size_ = cv::Size(options.input_width_px > 0 ? options.input_width_px : native.width,
                         options.input_height_px > 0 ? options.input_height_px : native.height);
  try {
    net_ = cv::dnn::readNetFromDarknet(model.cfg.string(), model.weights.string());
  } catch (const cv::Exception& e) {
    throw std::runtime_error(fmt::format("cannot load Darknet model {} + {}: {}",
                                         model.cfg.string(), model.weights.string(), e.what()));
  }
  if (net_.empty()) {
    throw std::runtime_error(fmt::format("cannot load Darknet model {} + {}", model.cfg.string(),
                                         model.weights.string()));
  }
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  output_names_ = net_.getUnconnectedOutLayersNames();
}

std::vector<Detection> YoloDetector::Detect(const Frame& frame) {
  const cv::Mat& image = frame.bgr;
  if (image.empty()) return {};
  // Network input pixel = image pixel * scale + offset.
  double scale_x = static_cast<double>(input_size_.width) / image.cols;
  double scale_y = static_cast<double>(input_size_.height) / image.rows;
  cv::Point2d offset(0, 0);
  cv::Mat blob;
  if (options_.letterbox) {
    scale_x = scale_y = std::min(scale_x, scale_y);
    const cv::Size scaled(static_cast<int>(std::round(image.cols * scale_x)),
                          static_cast<int>(std::round(image.rows * scale_y)));
    // Whole-pixel padding, centred.
    const cv::Point pad((input_size_.width - scaled.width) / 2,
                        (input_size_.height - scaled.height) / 2);
    offset = pad;
    canvas_.create(input_size_, CV_8UC3);
    canvas_.setTo(cv::Scalar::all(127));  // Darknet pads with mid grey
    cv::resize(image, canvas_(cv::Rect(pad, scaled)), scaled, 0, 0, cv::INTER_LINEAR);
    blob = cv::dnn::blobFromImage(canvas_, 1 / 255.0, cv::Size(), cv::Scalar(), true, false);
  } else {
    blob = cv::dnn::blobFromImage(image, 1 / 255.0, input_size_, cv::Scalar(), true, false);
  }
  net_.setInput(blob);
  net_.forward(outputs_, output_names_);

  // Candidates: each row is cx, cy, w, h (0..1 of the input), objectness, class scores (already
  // multiplied by objectness); a row's class is its best score.
  std::vector<cv::Rect2d> boxes;
  std::vector<float> scores;
  std::vector<int> class_ids;
  for (const cv::Mat& output : outputs_) {
    for (int row = 0; row < output.rows; ++row) {
      const float* values = output.ptr<float>(row);
      const cv::Mat class_scores = output.row(row).colRange(5, output.cols);
      cv::Point best;
      double best_score = 0;
      cv::minMaxLoc(class_scores, nullptr, &best_score, nullptr, &best);
      if (best_score < options_.confidence_threshold) continue;
      const double cx = values[0] * input_size_.width, cy = values[1] * input_size_.height;
      const double w = values[2] * input_size_.width, h = values[3] * input_size_.height;
      boxes.emplace_back((cx - w / 2 - offset.x) / scale_x, (cy - h / 2 - offset.y) / scale_y,
                         w / scale_x, h / scale_y);
      scores.push_back(static_cast<float>(best_score));
      class_ids.push_back(best.x);
    }
  }

  std::vector<int> kept;
  if (options_.nms_per_class) {
    std::map<int, std::vector<int>> by_class;
    for (size_t i = 0; i < class_ids.size(); ++i) by_class[class_ids[i]].push_back(static_cast<int>(i));
    for (const auto& [class_id, indices] : by_class) {
      for (int k : Suppress(boxes, scores, indices, options_.nms_iou_threshold)) kept.push_back(k);
    }
  } else {
    std::vector<int> all(boxes.size());
    std::iota(all.begin(), all.end(), 0);
    kept = Suppress(boxes, scores, all, options_.nms_iou_threshold);
  }

  const auto& names = CocoClassNames();
  std::vector<Detection> detections;
  for (int k : kept) {
    const auto i = static_cast<size_t>(k);
    const int class_id = class_ids[i];
    if (!options_.keep_class_ids.empty() && options_.keep_class_ids.count(class_id) == 0) continue;
    const cv::Rect2d clipped = boxes[i] & cv::Rect2d(0, 0, image.cols, image.rows);
    if (clipped.area() <= 0) continue;
    Detection& detection = detections.emplace_back();
    detection.frame_index = frame.index;
    detection.t = frame.t;
    detection.class_id = class_id;
    detection.class_name = class_id < static_cast<int>(names.size())
                               ? names[static_cast<size_t>(class_id)]
                               : fmt::format("class{}", class_id);
    detection.confidence = scores[i];
    detection.box_px = cv::Rect2f(clipped);
  }
  std::sort(detections.begin(), detections.end(),
            [](const Detection& a, const Detection& b) { return a.confidence > b.confidence; });
  return detections;
}

}  // namespace amaius
