#include "core/detections_csv.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

namespace fs = std::filesystem;

TEST(DetectionsCsv, RoundTripsWithThePapersHeader) {
  const fs::path path = fs::temp_directory_path() / "amaius_detections_test.csv";
  Detection chair{.frame_index = 12, .t = FromSeconds(0.4), .class_id = 56, .class_name = "chair",
                  .confidence = 0.875f, .box_px = cv::Rect2f(10.5f, 20.f, 100.f, 200.25f)};
  Detection table = chair;
  table.class_id = 60;
  table.class_name = "dining table";
  {
    DetectionsCsvWriter writer(path);
    writer.Write(chair);
    writer.Write(table);
    writer.Close();
  }
  std::ifstream file(path);
  std::string header;
  std::getline(file, header);
  EXPECT_EQ(header, "frame,t,class,confidence,x,y,w,h");

  const DetectionsCsv csv = ReadDetectionsCsv(path);
  ASSERT_TRUE(csv.errors.empty());
  ASSERT_EQ(csv.detections.size(), 2u);
  EXPECT_EQ(csv.detections[0].frame_index, 12);
  EXPECT_NEAR(ToSeconds(csv.detections[0].t), 0.4, 1e-6);
  EXPECT_EQ(csv.detections[0].class_id, 56);
  EXPECT_FLOAT_EQ(csv.detections[0].confidence, 0.875f);
  EXPECT_NEAR(csv.detections[0].box_px.height, 200.25f, 0.06f);
  EXPECT_EQ(csv.detections[1].class_name, "dining table");
}

TEST(DetectionsCsv, ReportsMalformedLinesAndKeepsTheRest) {
  const fs::path path = fs::temp_directory_path() / "amaius_detections_bad.csv";
  std::ofstream(path) << "frame,t,class,confidence,x,y,w,h\n"
                      << "1,0.1,chair,0.5,1,2,3,4\n"
                      << "2,0.2,unicorn,0.5,1,2,3,4\n"
                      << "3,0.3,chair,0.5,1,2\n"
                      << "4,abc,chair,0.5,1,2,3,4\n"
                      << "5,0.5,chair,0.5,1,2,-3,4\n"
                      << "6,0.6,tv,0.9,1,2,3,4\n";
  const DetectionsCsv csv = ReadDetectionsCsv(path);
  ASSERT_EQ(csv.detections.size(), 2u);
  EXPECT_EQ(csv.detections[1].frame_index, 6);
  ASSERT_EQ(csv.errors.size(), 4u);
  EXPECT_NE(csv.errors[0].find("amaius_detections_bad.csv:3:"), std::string::npos);
}

TEST(DetectionsCsv, MissingHeaderIsAnError) {
  const fs::path path = fs::temp_directory_path() / "amaius_detections_noheader.csv";
  std::ofstream(path) << "1,0.1,chair,0.5,1,2,3,4\n";
  EXPECT_THROW(ReadDetectionsCsv(path), std::runtime_error);
}

}  // namespace
}  // namespace amaius
