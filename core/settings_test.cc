#include "core/settings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/camera_profile.h"
#include "core/config_reader.h"

namespace amaius {
namespace {

using ::testing::HasSubstr;

// A file named after the running test: CTest runs tests in parallel.
std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  auto path = std::filesystem::temp_directory_path() / ("amaius_" + test + "_" + name);
  std::ofstream(path) << text;
  return path;
}

// The message of the ConfigError that loading text raises.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const auto path = WriteTemp("settings.yaml", text);
  try {
    LoadSettings(path, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Settings, ShippedConfigLoadsAndDocumentsTheDefaults) {
  const Settings shipped = LoadSettings(DefaultConfigDir() / "amaius.yaml");
  EXPECT_EQ(shipped, Settings{});
}

TEST(Settings, EmptyFileGivesDefaults) { EXPECT_EQ(ErrorOf(""), "no error"); }

TEST(Settings, UnknownKeyNamesFileLineAndKey) {
  const std::string error = ErrorOf("detector:\n  model: x\n  confidance_threshold: 0.3\n");
  EXPECT_THAT(error, HasSubstr("amaius_UnknownKeyNamesFileLineAndKey_settings.yaml:3"));
  EXPECT_THAT(error, HasSubstr("unknown key 'detector.confidance_threshold'"));
  EXPECT_THAT(error, HasSubstr("confidence_threshold"));  // lists what is known
}

TEST(Settings, UnknownSectionIsAnError) {
  EXPECT_THAT(ErrorOf("detektor: {}\n"), HasSubstr(":1: unknown key 'detektor'"));
}

TEST(Settings, WrongTypeSaysWhatWasExpected) {
  EXPECT_THAT(ErrorOf("detector:\n  workers: two\n"),
              HasSubstr(":2: detector.workers: expected an integer in [1, 64], got 'two'"));
  EXPECT_THAT(ErrorOf("detector:\n  letterbox: maybe\n"),
              HasSubstr("detector.letterbox: expected true or false, got 'maybe'"));
  EXPECT_THAT(ErrorOf("detector:\n  obstacle_classes: chair\n"),
              HasSubstr("detector.obstacle_classes: expected a list of strings, got 'chair'"));
  EXPECT_THAT(ErrorOf("video: 3\n"), HasSubstr(":1: video: expected a map, got '3'"));
}

TEST(Settings, OutOfRangeSaysTheRange) {
  EXPECT_THAT(ErrorOf("detector:\n  confidence_threshold: 1.5\n"),
              HasSubstr(":2: detector.confidence_threshold: expected a number in [0, 1], got '1.5'"));
  EXPECT_THAT(ErrorOf("detector:\n  input_width_px: 300\n"),
              HasSubstr("detector.input_width_px: expected 0 or a multiple of 32"));
  EXPECT_THAT(ErrorOf("log:\n  level: loud\n"),
              HasSubstr("log.level: expected one of trace, debug, info"));
  EXPECT_THAT(ErrorOf("detector:\n  obstacle_classes: [chair, door]\n"),
              HasSubstr("'door' is not one"));
  EXPECT_THAT(ErrorOf("mapping:\n  floor_standing_classes: [wardrobe]\n"),
              HasSubstr("mapping.floor_standing_classes: expected COCO class names ('wardrobe'"));
  EXPECT_THAT(ErrorOf("mapping:\n  keep_confidence: 0.5\n"),
              HasSubstr("mapping.keep_confidence: expected at most min_confidence"));
}

TEST(Settings, ReportsEveryErrorAtOnce) {
  const std::string error = ErrorOf("detector:\n  workers: 0\n  nms_iou_threshold: -1\n");
  EXPECT_THAT(error, HasSubstr("detector.workers"));
  EXPECT_THAT(error, HasSubstr("detector.nms_iou_threshold"));
}

TEST(Settings, InvalidYamlNamesTheLine) {
  EXPECT_THAT(ErrorOf("detector:\n  model: [unclosed\n"), HasSubstr("invalid YAML"));
}

TEST(Settings, MissingFileIsAnError) {
  EXPECT_THROW(LoadSettings("/nonexistent/amaius.yaml"), ConfigError);
}

TEST(Settings, CommandLineOverridesTheFile) {
  const auto path = WriteTemp("override.yaml", "detector:\n  workers: 3\n");
  const Settings settings =
      LoadSettings(path, {"detector.workers=2", "log.level=debug", "detector.obstacle_classes=[chair]"});
  EXPECT_EQ(settings.detector.workers, 2);
  EXPECT_EQ(settings.log.level, "debug");
  EXPECT_EQ(settings.detector.obstacle_classes, std::vector<std::string>{"chair"});
}

TEST(Settings, BadOverrideSaysItCameFromTheCommandLine) {
  EXPECT_THAT(ErrorOf("", {"detector.workers=-4"}),
              HasSubstr("command line: detector.workers: expected an integer"));
  EXPECT_THAT(ErrorOf("", {"detector.wrkers=1"}),
              HasSubstr("command line: unknown key 'detector.wrkers'"));
  EXPECT_THAT(ErrorOf("", {"workers"}), HasSubstr("expected KEY=VALUE"));
}

TEST(CameraProfile, ShippedProfilesLoad) {
  const CameraProfile tello =
      LoadCameraProfile(ResolveCameraProfilePath("tello", DefaultConfigDir()));
  EXPECT_EQ(tello.width_px, 960);
  EXPECT_EQ(tello.height_px, 720);
  EXPECT_DOUBLE_EQ(tello.fx, 921.170702);
  EXPECT_DOUBLE_EQ(tello.distortion[0], -0.033458);
  // The optical axis (camera z) points along the body's forward axis.
  EXPECT_TRUE((tello.body_from_cam.linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitX()));
  const CameraProfile bebop =
      LoadCameraProfile(ResolveCameraProfilePath("bebop2", DefaultConfigDir()));
  EXPECT_EQ(bebop.width_px, 856);
  EXPECT_EQ(bebop.height_px, 480);
  EXPECT_DOUBLE_EQ(bebop.cy, 240.226888);
  // Its 16:9 frames fill a 16:9 network input; the Tello's keep the model's.
  EXPECT_EQ(bebop.detector_input_width_px, 448);
  EXPECT_EQ(bebop.detector_input_height_px, 256);
  EXPECT_EQ(tello.detector_input_width_px, 0);
}

TEST(CameraProfile, RejectsADetectorInputNotInMultiplesOf32) {
  const std::string camera = "width_px: 10\nheight_px: 10\nfx: 1\nfy: 1\ncx: 1\ncy: 1\n";
  for (const char* input : {"[448, 250]", "[448, 0]", "[-32, 32]", "[448.5, 256]", "[448]"}) {
    const auto path = WriteTemp("camera.yaml", camera + "detector_input_px: " + input + "\n");
    EXPECT_THROW(LoadCameraProfile(path), ConfigError) << input;
  }
  const auto path = WriteTemp("camera.yaml", camera + "detector_input_px: [448, 250]\n");
  try {
    LoadCameraProfile(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("detector_input_px: expected [width, height] in pixels"));
  }
}

TEST(CameraProfile, RejectsARotationThatIsNotOne) {
  const auto path = WriteTemp("camera.yaml",
                              "width_px: 10\nheight_px: 10\nfx: 1\nfy: 1\ncx: 1\ncy: 1\n"
                              "body_from_cam:\n  rotation: [1, 0, 0, 0, 2, 0, 0, 0, 1]\n");
  try {
    LoadCameraProfile(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(":8: body_from_cam.rotation: expected a row-major rotation"));
  }
}

}  // namespace
}  // namespace amaius
