#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgproc.hpp>

#include "drivers/video/test_clip.h"
#include "drivers/video/video_file_reader.h"
#include "drivers/video/video_file_writer.h"

namespace amaius {
namespace {

class VideoFileRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(VideoFileRoundTrip, ReadsBackEveryFrameWithItsTime) {
  const auto path = std::filesystem::temp_directory_path() / ("amaius_roundtrip." + GetParam());
  constexpr int kFrames = 24;
  {
    VideoFileWriter writer(path, 320, 240, 30, 12);
    for (int i = 0; i < kFrames; ++i) writer.Write(testing::ClipFrame(i, 320, 240));
    writer.Close();
  }
  VideoFileReader reader(path);
  EXPECT_EQ(reader.width_px(), 320);
  EXPECT_EQ(reader.height_px(), 240);
  EXPECT_NEAR(reader.fps(), 30.0, 0.01);
  int count = 0;
  while (auto frame = reader.Next()) {
    EXPECT_NEAR(ToSeconds(frame->t) - ToSeconds(Timestamp{0}), count / 30.0, 0.002)
        << "frame " << count;
    cv::Mat original;
    cv::cvtColor(testing::ClipFrame(count, 320, 240), original, cv::COLOR_BGR2GRAY);
    EXPECT_GT(cv::PSNR(original, frame->gray), 28.0) << "frame " << count;
    ++count;
  }
  EXPECT_EQ(count, kFrames);
  EXPECT_EQ(reader.decoder_stats().decode_errors, 0u);
}

INSTANTIATE_TEST_SUITE_P(Containers, VideoFileRoundTrip, ::testing::Values("mp4", "mkv", "h264"));

TEST(VideoFileReader, MissingFileNamesIt) {
  try {
    VideoFileReader reader("/nonexistent/clip.mp4");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/clip.mp4"), std::string::npos);
  }
}

TEST(VideoFileReader, NotAVideoIsAnError) {
  const auto path = std::filesystem::temp_directory_path() / "amaius_not_video.mp4";
  std::ofstream(path) << "this is not a video";
  EXPECT_THROW(VideoFileReader reader(path), std::runtime_error);
}

}  // namespace
}  // namespace amaius
