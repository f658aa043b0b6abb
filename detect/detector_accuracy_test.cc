// Detector accuracy on the labelled real photos of shared data, against the reference figures
// measured independently with OpenCV 4.6 DNN: yolo-fastest-1.1-xl, 320x320 stretched, RGB,
// 1/255, confidence = the best class score >= 0.25, NMS IoU 0.45, greedy same-class matching at
// IoU >= 0.5, obstacle classes only: precision 0.42, recall 0.20, chair 46 / 25 / 60.
//
// The reference is reproduced exactly with NMS within each class (NMS across classes keeps 7
// fewer chairs), and its overall figures only when detections carry the names of Darknet's
// coco.names: that file spells four obstacle classes differently (sofa, pottedplant,
// diningtable, tvmonitor), so the reference never matched couches, plants, tables and TVs.
// amaius names classes as COCO and the ground truth do, and scores higher.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "detect/detection_metrics.h"
#include "detect/yolo_detector.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

fs::path DataDir() {
  const char* env = std::getenv("AMAIUS_DATA");
  return env != nullptr ? fs::path(env) : fs::path(AMAIUS_DATA_DIR);
}

// Darknet's own class names, as the reference labelled its detections.
std::vector<std::string> DarknetNames() {
  std::ifstream file(fs::path(FindModel("yolo-fastest-1.1-xl", "").cfg).parent_path() /
                     "coco.names");
  std::vector<std::string> names;
  for (std::string line; std::getline(file, line);) names.push_back(line);
  EXPECT_EQ(names.size(), 80u) << "coco.names beside the model";
  return names;
}

DetectionScores ScoreFolder(const fs::path& folder, const YoloOptions& options,
                            const std::vector<std::string>& rename = {}) {
  YoloDetector detector(FindModel("yolo-fastest-1.1-xl", ""), options);
  std::map<std::string, std::vector<Detection>> by_image;
  for (const auto& entry : fs::directory_iterator(folder / "images")) {
    const cv::Mat image = cv::imread(entry.path().string());
    if (image.empty()) continue;
    auto detections = detector.Detect(image);
    for (Detection& d : detections) {
      if (!rename.empty()) d.class_name = rename.at(static_cast<size_t>(d.class_id));
    }
    by_image[entry.path().filename().string()] = std::move(detections);
  }
  const auto& obstacles = DefaultObstacleClasses();
  return ScoreDetections(by_image, ReadGroundTruthCsv(folder / "gt_boxes.csv"),
                         {obstacles.begin(), obstacles.end()});
}

void Print(const std::string& title, const DetectionScores& scores) {
  std::printf("%s\n%-14s %4s %4s %4s %9s %6s\n", title.c_str(), "class", "tp", "fp", "miss",
              "precision", "recall");
  auto row = [](const ClassScore& s) {
    std::printf("%-14s %4d %4d %4d %9.2f %6.2f\n", s.class_name.c_str(), s.true_positives,
                s.false_positives, s.missed, s.precision(), s.recall());
  };
  for (const ClassScore& s : scores.per_class) row(s);
  row(scores.total);
}

YoloOptions ReferenceOptions() {
  YoloOptions reference;
  reference.letterbox = false;
  return reference;
}

TEST(DetectorAccuracy, ReproducesTheReferenceOnIndoorOffice) {
  const fs::path folder = DataDir() / "detection" / "indoor_office";
  ASSERT_TRUE(fs::exists(folder / "gt_boxes.csv")) << "missing " << folder;
  const DetectionScores scores = ScoreFolder(folder, ReferenceOptions(), DarknetNames());
  Print("indoor_office, reference settings and Darknet class names", scores);
  EXPECT_NEAR(scores.total.precision(), 0.42, 0.03);
  EXPECT_NEAR(scores.total.recall(), 0.20, 0.03);
  const auto chair = std::find_if(scores.per_class.begin(), scores.per_class.end(),
                                  [](const ClassScore& s) { return s.class_name == "chair"; });
  ASSERT_NE(chair, scores.per_class.end());
  EXPECT_NEAR(chair->true_positives, 46, 1);
  EXPECT_NEAR(chair->false_positives, 25, 1);
  EXPECT_NEAR(chair->missed, 60, 1);
}

TEST(DetectorAccuracy, CocoNamesMatchEveryObstacleClass) {
  const fs::path folder = DataDir() / "detection" / "indoor_office";
  const DetectionScores scores = ScoreFolder(folder, ReferenceOptions());
  Print("indoor_office, reference settings and COCO class names", scores);
  for (const std::string name : {"couch", "potted plant", "dining table", "tv"}) {
    const auto it = std::find_if(scores.per_class.begin(), scores.per_class.end(),
                                 [&](const ClassScore& s) { return s.class_name == name; });
    ASSERT_NE(it, scores.per_class.end()) << name;
    EXPECT_GT(it->true_positives, 0) << name;
  }
  EXPECT_GT(scores.total.recall(), 0.30);
  EXPECT_GT(scores.total.precision(), 0.45);
}

}  // namespace
}  // namespace amaius
