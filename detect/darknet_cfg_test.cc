#include "detect/darknet_cfg.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace amaius {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Write(const std::string& name, const std::string& text) {
  fs::path path = fs::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

// The published yolov3.weights (248007048 bytes) and yolov3-tiny.weights (35434956 bytes) hold
// a 20-byte header and these many floats.
TEST(DarknetCfg, CountsYolov3WeightsAsThePublishedFile) {
  const DarknetCfg cfg = ReadDarknetCfg("/usr/share/darknet/cfg/yolov3.cfg");
  EXPECT_EQ(cfg.weight_count, 62001757);
  EXPECT_EQ(cfg.yolo_layers, 3);
  EXPECT_EQ(cfg.input_size, cv::Size(608, 608));
}

TEST(DarknetCfg, CountsYolov3TinyWeightsAsThePublishedFile) {
  const DarknetCfg cfg = ReadDarknetCfg("/usr/share/darknet/cfg/yolov3-tiny.cfg");
  EXPECT_EQ(cfg.weight_count, 8858734);
  EXPECT_EQ(cfg.yolo_layers, 2);
  EXPECT_EQ(cfg.input_size, cv::Size(416, 416));
}

TEST(DarknetCfg, RoutesWithGroupsSizeTheNextConvolution) {
  // yolov4-tiny style: a route keeping half the channels of one layer.
  const fs::path path = Write("amaius_route.cfg",
                              "[net]\nwidth=64\nheight=32\nchannels=3\n"
                              "[convolutional]\nbatch_normalize=1\nfilters=8\nsize=3\n"
                              "[route]\nlayers=-1\ngroups=2\ngroup_id=1\n"
                              "[convolutional]\nfilters=4\nsize=1\n"
                              "[route]\nlayers=-1,-3\n"
                              "[convolutional]\nfilters=2\nsize=1\n[yolo]\n");
  const DarknetCfg cfg = ReadDarknetCfg(path);
  // conv 3->8 (3x3, BN): 32 + 8*3*9; conv 4->4 (1x1): 4 + 16; conv 12->2: 2 + 24.
  EXPECT_EQ(cfg.weight_count, 32 + 216 + 20 + 26);
  EXPECT_EQ(cfg.input_size, cv::Size(64, 32));
  EXPECT_EQ(cfg.yolo_layers, 1);
}

TEST(DarknetCfg, MalformedFilesNameTheLine) {
  EXPECT_THAT([] {
    try {
      ReadDarknetCfg(Write("amaius_bad1.cfg", "[net]\nwidth=64\nheight=64\n[route]\nlayers=-5\n"));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), HasSubstr("amaius_bad1.cfg:4: [route] layer '-5' does not exist"));
  EXPECT_THROW(ReadDarknetCfg(Write("amaius_bad2.cfg", "[convolutional]\nfilters=2\n")),
               std::runtime_error);
  EXPECT_THROW(ReadDarknetCfg(Write("amaius_bad3.cfg", "[net]\nwidth=x\nheight=2\n")),
               std::runtime_error);
  EXPECT_THROW(ReadDarknetCfg("/nonexistent.cfg"), std::runtime_error);
}

TEST(DarknetCfg, WeightsOfTheWrongSizeAreRejected) {
  const DarknetCfg cfg{.input_size = {32, 32}, .weight_count = 10};
  std::ofstream(fs::temp_directory_path() / "amaius_ok.weights") << std::string(60, '\0');
  EXPECT_NO_THROW(CheckDarknetWeights(cfg, fs::temp_directory_path() / "amaius_ok.weights"));
  std::ofstream(fs::temp_directory_path() / "amaius_short.weights") << std::string(59, '\0');
  EXPECT_THROW(CheckDarknetWeights(cfg, fs::temp_directory_path() / "amaius_short.weights"),
               std::runtime_error);
}

}  // namespace
}  // namespace amaius
