#include "detect/detection_metrics.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

Detection Make(const std::string& name, float confidence, cv::Rect2f box) {
  return Detection{.class_name = name, .confidence = confidence, .box_px = box};
}

TEST(DetectionMetrics, IoUOfOverlappingBoxes) {
  EXPECT_DOUBLE_EQ(IoU({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(IoU({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(IoU({0, 0, 10, 10}, {20, 20, 5, 5}), 0.0);
}

TEST(DetectionMetrics, GreedyMatchingBestFirstSameClass) {
  const std::vector<GroundTruthBox> truth = {{"a.jpg", "chair", {0, 0, 100, 100}},
                                             {"a.jpg", "chair", {200, 0, 100, 100}},
                                             {"a.jpg", "tv", {0, 200, 50, 50}},
                                             {"a.jpg", "", {0, 300, 50, 50}},
                                             {"b.jpg", "couch", {0, 0, 300, 100}}};
  std::map<std::string, std::vector<Detection>> by_image;
  by_image["a.jpg"] = {
      Make("chair", 0.9f, {5, 5, 100, 100}),    // matches chair 1
      Make("chair", 0.8f, {0, 0, 100, 100}),    // chair 1 already claimed: false positive
      Make("tv", 0.7f, {200, 0, 100, 100}),     // wrong class at chair 2: false positive
      Make("person", 0.9f, {0, 300, 50, 50}),   // not scored
  };
  by_image["c.jpg"] = {Make("couch", 0.6f, {0, 0, 10, 10})};  // no truth there
  const DetectionScores scores = ScoreDetections(by_image, truth, {"chair", "tv", "couch"});
  ASSERT_EQ(scores.per_class.size(), 3u);
  const ClassScore& chair = scores.per_class[0];
  EXPECT_EQ(chair.class_name, "chair");
  EXPECT_EQ(chair.true_positives, 1);
  EXPECT_EQ(chair.false_positives, 1);
  EXPECT_EQ(chair.missed, 1);
  const ClassScore& couch = scores.per_class[1];
  EXPECT_EQ(couch.false_positives, 1);
  EXPECT_EQ(couch.missed, 1);
  const ClassScore& tv = scores.per_class[2];
  EXPECT_EQ(tv.false_positives, 1);
  EXPECT_EQ(tv.missed, 1);
  EXPECT_EQ(scores.total.true_positives, 1);
  EXPECT_EQ(scores.total.false_positives, 3);
  EXPECT_EQ(scores.total.missed, 3);
  EXPECT_DOUBLE_EQ(scores.total.precision(), 0.25);
  EXPECT_DOUBLE_EQ(scores.total.recall(), 0.25);
}

TEST(DetectionMetrics, BelowThresholdIsAFalsePositive) {
  const std::vector<GroundTruthBox> truth = {{"a.jpg", "chair", {0, 0, 100, 100}}};
  std::map<std::string, std::vector<Detection>> by_image;
  by_image["a.jpg"] = {Make("chair", 0.9f, {40, 0, 100, 100})};  // IoU 60/140
  const DetectionScores scores = ScoreDetections(by_image, truth, {"chair"});
  EXPECT_EQ(scores.total.true_positives, 0);
  EXPECT_EQ(scores.total.false_positives, 1);
  EXPECT_EQ(scores.total.missed, 1);
  EXPECT_EQ(ScoreDetections(by_image, truth, {"chair"}, 0.4).total.true_positives, 1);
}

}  // namespace
}  // namespace amaius
