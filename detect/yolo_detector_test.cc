#include "detect/yolo_detector.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "detect/darknet_cfg.h"
#include "detect/detector_pool.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

const char* kDarknetData = "/usr/share/darknet/data/";

cv::Mat Image(const std::string& name) {
  cv::Mat image = cv::imread(kDarknetData + name);
  if (image.empty()) ADD_FAILURE() << "missing " << kDarknetData << name << " (Debian darknet)";
  return image;
}

ModelFiles Xl() { return FindModel("yolo-fastest-1.1-xl", ""); }

YoloOptions AllClasses(bool letterbox) {
  YoloOptions options;
  options.letterbox = letterbox;
  return options;
}

YoloOptions Obstacles() { return YoloOptions::From(DetectorSettings{}); }

const Detection* Find(const std::vector<Detection>& detections, const std::string& name) {
  for (const Detection& d : detections) {
    if (d.class_name == name) return &d;
  }
  return nullptr;
}

bool CentreInside(const Detection& d, const cv::Rect2f& region) {
  return region.contains((d.box_px.tl() + d.box_px.br()) * 0.5f);
}

class DogJpg : public ::testing::TestWithParam<bool> {};

TEST_P(DogJpg, FindsDogBicycleAndCarWhereTheyAre) {
  YoloDetector detector(Xl(), AllClasses(GetParam()));
  EXPECT_EQ(detector.input_size(), cv::Size(320, 320));
  const auto detections = detector.Detect(Image("dog.jpg"));  // 768x576
  const Detection* dog = Find(detections, "dog");
  const Detection* bicycle = Find(detections, "bicycle");
  const Detection* car = Find(detections, "car");
  ASSERT_TRUE(dog && bicycle && car);
  EXPECT_TRUE(CentreInside(*dog, {100, 300, 250, 250})) << dog->box_px;      // lower left
  EXPECT_TRUE(CentreInside(*bicycle, {200, 150, 300, 250})) << bicycle->box_px;  // middle
  EXPECT_TRUE(CentreInside(*car, {450, 50, 300, 150})) << car->box_px;       // upper right
  EXPECT_GT(dog->confidence, 0.5f);
  for (const Detection& d : detections) EXPECT_GE(d.confidence, 0.25f);
}

INSTANTIATE_TEST_SUITE_P(LetterboxAndStretched, DogJpg, ::testing::Bool());

TEST(YoloDetector, ObstacleFilterKeepsOnlyTheBicycleOnDogJpg) {
  YoloDetector detector(Xl(), Obstacles());
  const auto detections = detector.Detect(Image("dog.jpg"));
  ASSERT_EQ(detections.size(), 1u);
  EXPECT_EQ(detections[0].class_name, "bicycle");
  EXPECT_EQ(detections[0].class_id, 1);
}

TEST(YoloDetector, PersonJpgHasNoObstacles) {
  YoloDetector all(Xl(), AllClasses(true));
  const auto everything = all.Detect(Image("person.jpg"));  // 640x424
  ASSERT_TRUE(Find(everything, "person") && Find(everything, "dog"));
  // This small model takes the horse for a cow or a sheep, but it finds it.
  const bool animal_at_horse = std::any_of(everything.begin(), everything.end(), [](const auto& d) {
    return (d.class_name == "horse" || d.class_name == "cow" || d.class_name == "sheep") &&
           CentreInside(d, {400, 150, 240, 200});
  });
  EXPECT_TRUE(animal_at_horse);
  YoloDetector detector(Xl(), Obstacles());
  EXPECT_TRUE(detector.Detect(Image("person.jpg")).empty());
}

TEST(YoloDetector, StampsDetectionsWithTheFrame) {
  YoloDetector detector(Xl(), AllClasses(true));
  Frame frame{.index = 42, .t = std::chrono::milliseconds(1400), .bgr = Image("dog.jpg")};
  const auto detections = detector.Detect(frame);
  ASSERT_FALSE(detections.empty());
  for (const Detection& d : detections) {
    EXPECT_EQ(d.frame_index, 42);
    EXPECT_EQ(d.t, std::chrono::milliseconds(1400));
  }
}

TEST(YoloDetector, CrossClassNmsNeverKeepsMoreThanPerClass) {
  YoloOptions per_class = AllClasses(true);
  per_class.confidence_threshold = 0.05f;
  YoloOptions across = per_class;
  across.nms_per_class = false;
  const cv::Mat image = Image("horses.jpg");
  const size_t kept_per_class = YoloDetector(Xl(), per_class).Detect(image).size();
  const size_t kept_across = YoloDetector(Xl(), across).Detect(image).size();
  EXPECT_LT(kept_across, kept_per_class);
}

TEST(YoloDetector, LoadsTheSmallerModelAndAnotherInputSize) {
  YoloOptions options = AllClasses(true);
  options.input_width_px = options.input_height_px = 416;
  YoloDetector detector(FindModel("yolo-fastest-1.1", ""), options);
  EXPECT_EQ(detector.input_size(), cv::Size(416, 416));
  EXPECT_TRUE(Find(detector.Detect(Image("dog.jpg")), "dog"));
}

TEST(YoloDetector, TakesTheCamerasInputUnlessTheSettingsNameOne) {
  CameraProfile bebop;
  bebop.detector_input_width_px = 448;
  bebop.detector_input_height_px = 256;
  DetectorSettings settings;
  const YoloOptions camera = YoloOptions::From(settings, &bebop);
  EXPECT_EQ(camera.input_width_px, 448);
  EXPECT_EQ(camera.input_height_px, 256);
  EXPECT_EQ(YoloOptions::From(settings).input_width_px, 0);  // the cfg's
  settings.input_width_px = settings.input_height_px = 320;
  EXPECT_EQ(YoloOptions::From(settings, &bebop).input_width_px, 320);
  YoloDetector detector(Xl(), YoloOptions::From(DetectorSettings{}, &bebop));
  EXPECT_EQ(detector.input_size(), cv::Size(448, 256));
  EXPECT_TRUE(Find(detector.Detect(Image("dog.jpg")), "bicycle"));
}

// yolov3-tiny's weights are not on this machine: made-up weights of the right size check that
// its cfg loads and runs through the same code.
TEST(YoloDetector, RunsYolov3TinyFromItsDebianCfg) {
  const fs::path folder = fs::temp_directory_path() / "amaius_yolov3_tiny";
  fs::create_directories(folder);
  fs::copy_file("/usr/share/darknet/cfg/yolov3-tiny.cfg", folder / "yolov3-tiny.cfg",
                fs::copy_options::overwrite_existing);
  const DarknetCfg cfg = ReadDarknetCfg(folder / "yolov3-tiny.cfg");
  {
    std::ofstream weights(folder / "yolov3-tiny.weights", std::ios::binary);
    const int32_t version[3] = {0, 2, 0};
    const uint64_t seen = 0;
    weights.write(reinterpret_cast<const char*>(version), sizeof(version));
    weights.write(reinterpret_cast<const char*>(&seen), sizeof(seen));
    const std::vector<float> values(static_cast<size_t>(cfg.weight_count), 0.01f);
    weights.write(reinterpret_cast<const char*>(values.data()),
                  static_cast<std::streamsize>(values.size() * sizeof(float)));
  }
  YoloOptions options = AllClasses(true);
  options.input_width_px = options.input_height_px = 320;
  YoloDetector detector(FindModel("yolov3-tiny", folder.string()), options);
  EXPECT_EQ(detector.input_size(), cv::Size(320, 320));
  for (const Detection& d : detector.Detect(Image("dog.jpg"))) {
    EXPECT_GE(d.class_id, 0);
    EXPECT_LT(d.class_id, 80);
  }
  // A truncated weights file is refused with a clear error.
  fs::resize_file(folder / "yolov3-tiny.weights", 1000);
  EXPECT_THROW(YoloDetector(FindModel("yolov3-tiny", folder.string()), options), std::runtime_error);
}

TEST(DetectorPool, ReturnsDetectionsInFrameOrderMatchingOneDetector) {
  const std::vector<cv::Mat> images = {Image("dog.jpg"), Image("person.jpg"), Image("horses.jpg")};
  YoloDetector single(Xl(), AllClasses(true));
  DetectorPool pool(Xl(), AllClasses(true), 2, 3);
  constexpr int kFrames = 9;
  std::thread producer([&] {
    for (int i = 0; i < kFrames; ++i) pool.Submit(Frame{.index = i, .bgr = images[i % 3]});
    pool.Close();
  });
  int expected = 0;
  while (auto result = pool.Next()) {
    EXPECT_EQ(result->frame.index, expected);
    const auto reference = single.Detect(images[static_cast<size_t>(expected % 3)]);
    ASSERT_EQ(result->detections.size(), reference.size());
    for (size_t k = 0; k < reference.size(); ++k) {
      EXPECT_EQ(result->detections[k].class_id, reference[k].class_id);
      EXPECT_NEAR(result->detections[k].box_px.x, reference[k].box_px.x, 0.01);
    }
    ++expected;
  }
  producer.join();
  EXPECT_EQ(expected, kFrames);
  EXPECT_EQ(pool.errors(), 0u);
}

}  // namespace
}  // namespace amaius
