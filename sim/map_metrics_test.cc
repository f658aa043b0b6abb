#include "sim/map_metrics.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

MapObject Chair(double x, double y) {
  return {"chair", {x, y, 0.45}, {0.5, 0.5, 0.9}, 0};
}

TEST(MapMetrics, APerfectMapScoresPerfectly) {
  MapFile truth;
  truth.objects = {Chair(0, 0), Chair(2, 0), {"dining table", {5, 1, 0.375}, {1.2, 0.7, 0.75}, 0.3}};
  const ObjectMetrics metrics = EvaluateObjects(truth, truth);
  EXPECT_EQ(metrics.all.matched, 3);
  for (const ThresholdScore& s : metrics.all.scores) EXPECT_DOUBLE_EQ(s.f1, 1.0);
  EXPECT_NEAR(metrics.all.mean_iou_3d, 1.0, 1e-5);
  EXPECT_NEAR(metrics.all.mean_iou_footprint, 1.0, 1e-5);
  EXPECT_EQ(metrics.all.duplicates + metrics.all.phantoms, 0);
}

TEST(MapMetrics, CountsOffsetsDuplicatesAndPhantoms) {
  MapFile truth, estimate;
  truth.objects = {Chair(0, 0), Chair(2, 0)};
  estimate.objects = {Chair(0.3, 0),   // 0.3 m off: matched at 0.5 and 1 m, not at 0.25
                      Chair(2.1, 0),   // 0.1 m off
                      Chair(1.9, 0.3), // a duplicate of the second chair
                      Chair(6, 6)};    // a phantom
  const ObjectMetrics metrics = EvaluateObjects(truth, estimate);
  ASSERT_EQ(metrics.per_class.size(), 1u);
  const ObjectClassMetrics& chair = metrics.per_class[0];
  EXPECT_EQ(chair.scores[0].true_positives, 1);
  EXPECT_EQ(chair.scores[1].true_positives, 2);
  EXPECT_DOUBLE_EQ(chair.scores[1].precision, 0.5);
  EXPECT_DOUBLE_EQ(chair.scores[1].recall, 1.0);
  EXPECT_EQ(chair.duplicates, 1);
  EXPECT_EQ(chair.phantoms, 1);
  EXPECT_NEAR(chair.mean_centroid_error_m, 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(metrics.duplicate_rate, 0.25);
}

TEST(MapMetrics, ABoxTurnedAQuarterWithItsSidesSwappedHasNoSizeError) {
  MapFile truth, estimate;
  truth.objects = {{"bench", {0, 0, 0.25}, {1.4, 0.45, 0.5}, M_PI / 2}};
  estimate.objects = {{"bench", {0, 0, 0.25}, {0.45, 1.4, 0.5}, 0}};
  EXPECT_NEAR(EvaluateObjects(truth, estimate).all.mean_size_error_m, 0, 1e-12);
  estimate.objects[0].size_m = {1.4, 0.45, 0.5};  // the same yaw as the estimate's: crosswise
  EXPECT_NEAR(EvaluateObjects(truth, estimate).all.mean_size_error_m, 0.95 * 2 / 3, 1e-12);
}

TEST(MapMetrics, ClassesNeverMatchEachOther) {
  MapFile truth, estimate;
  truth.objects = {Chair(0, 0)};
  estimate.objects = {{"couch", {0, 0, 0.45}, {0.5, 0.5, 0.9}, 0}};
  const ObjectMetrics metrics = EvaluateObjects(truth, estimate);
  EXPECT_EQ(metrics.all.matched, 0);
  EXPECT_EQ(metrics.all.phantoms, 1);
}

TEST(MapMetrics, AClassTheDetectorCannotReportStaysOutOfTheTotals) {
  MapFile truth, estimate;
  truth.objects = {Chair(0, 0), {"waste bin", {3, 0, 0.3}, {0.35, 0.35, 0.6}, 0}};
  estimate.objects = {Chair(0.1, 0)};
  const ObjectMetrics all_scored = EvaluateObjects(truth, estimate);
  EXPECT_DOUBLE_EQ(all_scored.all.scores[1].recall, 0.5);
  const ObjectMetrics metrics = EvaluateObjects(truth, estimate, {"chair", "couch"});
  EXPECT_EQ(metrics.all.ground_truth, 1);
  EXPECT_DOUBLE_EQ(metrics.all.scores[1].recall, 1.0);
  ASSERT_EQ(metrics.per_class.size(), 2u);
  EXPECT_FALSE(metrics.per_class[1].scored);  // still reported, with its miss
  EXPECT_EQ(metrics.per_class[1].ground_truth, 1);
  EXPECT_NE(FormatText(metrics).find("waste bin *"), std::string::npos);
}

TEST(MapMetrics, IoUOfShiftedAndRotatedBoxes) {
  const MapObject a{"chair", {0, 0, 0.5}, {1, 1, 1}, 0};
  const MapObject shifted{"chair", {0.5, 0, 0.5}, {1, 1, 1}, 0};
  EXPECT_NEAR(FootprintIoU(a, shifted), 0.5 / 1.5, 1e-5);
  const MapObject higher{"chair", {0, 0, 1.0}, {1, 1, 1}, 0};
  EXPECT_NEAR(BoxIoU3d(a, higher), 0.5 / 1.5, 1e-5);
  const MapObject turned{"chair", {0, 0, 0.5}, {1, 1, 1}, M_PI / 4};
  // A square turned 45 degrees overlaps the original in a regular octagon of area 2(sqrt2 - 1).
  const double octagon = 2 * (std::sqrt(2.0) - 1);
  EXPECT_NEAR(FootprintIoU(a, turned), octagon / (2 - octagon), 1e-4);
}

TEST(MapMetrics, PassageWidthErrorsAndVerdicts) {
  MapFile truth, estimate;
  truth.passages = {{"wide", {0, 0}, {5, 0}, 1.45}, {"narrow", {0, 3}, {5, 3}, 0.75}, {"lost", {0, 9}, {5, 9}, 0.9}};
  estimate.passages = {{"", {0.2, 0.1}, {4.8, 0.1}, 1.40}, {"", {1, 3.1}, {4, 3.1}, 0.86}};
  const PassageMetrics metrics = EvaluatePassages(truth, estimate);
  ASSERT_EQ(metrics.passages.size(), 3u);
  EXPECT_NEAR(metrics.passages[0].error_m, -0.05, 1e-9);
  EXPECT_NEAR(metrics.passages[1].error_m, 0.11, 1e-9);
  EXPECT_FALSE(metrics.passages[2].found);
  EXPECT_EQ(metrics.confusion[0][0], 1);  // pass -> pass
  EXPECT_EQ(metrics.confusion[2][1], 1);  // fail -> pinch: a dangerous error
  EXPECT_EQ(metrics.confusion[1][3], 1);  // pinch -> missed
  EXPECT_NEAR(metrics.mean_absolute_error_m, 0.08, 1e-9);
  EXPECT_EQ(WidthVerdict(0.915), Verdict::kPass);
  EXPECT_EQ(WidthVerdict(0.815), Verdict::kPinch);
  EXPECT_EQ(WidthVerdict(0.8149), Verdict::kFail);
}

TEST(MapMetrics, APassageTakesTheEstimateThatRunsAlongItNotAStubOffItsSide) {
  MapFile truth, estimate;
  truth.passages = {{"corridor", {0, 0}, {6, 0}, 1.45}};
  // The corridor measured along its length, and a short gap behind a table that ends on its line.
  estimate.passages = {{"", {0.1, 0.05}, {5.9, -0.05}, 1.40}, {"", {3.0, 0.0}, {3.3, 0.6}, 0.66}};
  PassageMetrics metrics = EvaluatePassages(truth, estimate);
  ASSERT_TRUE(metrics.passages[0].found);
  EXPECT_NEAR(metrics.passages[0].estimated_width_m, 1.40, 1e-9);
  std::swap(estimate.passages[0], estimate.passages[1]);
  metrics = EvaluatePassages(truth, estimate);
  EXPECT_NEAR(metrics.passages[0].estimated_width_m, 1.40, 1e-9);
  // Two that run as far along it: the nearer.
  estimate.passages = {{"", {0, 0.8}, {6, 0.8}, 1.0}, {"", {0, 0.2}, {6, 0.2}, 1.2}};
  EXPECT_NEAR(EvaluatePassages(truth, estimate).passages[0].estimated_width_m, 1.2, 1e-9);
}

}  // namespace
}  // namespace amaius
