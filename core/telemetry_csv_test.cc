#include "core/telemetry_csv.h"

#include <gtest/gtest.h>

#include <fstream>

namespace amaius {
namespace {

namespace fs = std::filesystem;

TEST(TelemetryCsv, RoundTripsWithTheRecordingHeader) {
  const fs::path path = fs::temp_directory_path() / "amaius_telemetry_roundtrip.csv";
  TelemetrySample with_range{.t = FromSeconds(1.25), .velocity_forward_m_s = 0.5, .velocity_left_m_s = -0.1,
                             .velocity_up_m_s = 0.2, .roll_rad = 0.01, .pitch_rad = -0.02, .yaw_rad = 1.5,
                             .height_m = 1.23, .range_m = 1.3, .battery_percent = 80};
  TelemetrySample without_range = with_range;
  without_range.range_m.reset();
  {
    TelemetryCsvWriter writer(path);
    writer.Write(with_range);
    writer.Write(without_range);
    writer.Close();
  }
  std::ifstream file(path);
  std::string header;
  std::getline(file, header);
  EXPECT_EQ(header, "t,vx,vy,vz,roll,pitch,yaw,height,range,battery");
  const TelemetryCsv csv = ReadTelemetryCsv(path);
  ASSERT_TRUE(csv.errors.empty()) << csv.errors.front();
  ASSERT_EQ(csv.samples.size(), 2u);
  EXPECT_NEAR(ToSeconds(csv.samples[0].t), 1.25, 1e-9);
  EXPECT_DOUBLE_EQ(csv.samples[0].velocity_left_m_s, -0.1);
  EXPECT_DOUBLE_EQ(csv.samples[0].yaw_rad, 1.5);
  ASSERT_TRUE(csv.samples[0].range_m);
  EXPECT_DOUBLE_EQ(*csv.samples[0].range_m, 1.3);
  EXPECT_FALSE(csv.samples[1].range_m);
}

TEST(TelemetryCsv, ReportsMalformedRowsAndKeepsTheRest) {
  const fs::path path = fs::temp_directory_path() / "amaius_telemetry_bad.csv";
  std::ofstream(path) << "t,vx,vy,vz,roll,pitch,yaw,height,range,battery\n"
                      << "0.1,0,0,0,0,0,0,1,,90\n"
                      << "0.2,0,0,0,0,0,0,1,,\n"
                      << "0.3,x,0,0,0,0,0,1,,90\n"
                      << "0.4,0,0,0,0,0,0,1,1.1,90\n";
  const TelemetryCsv csv = ReadTelemetryCsv(path);
  EXPECT_EQ(csv.samples.size(), 2u);
  EXPECT_EQ(csv.errors.size(), 2u);
}

}  // namespace
}  // namespace amaius
