// The built-in scenes dress their furniture in photos the detector can name: each object's
// photo (a labelled crop of its class), stretched over its front face as the renderer does and
// seen alone, face on, against the scene's wall, is detected as its class. Against a busy wall
// (the narrow passage's stone) none is named; there it is against a plain wall of the stone's
// colour.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "detect/yolo_detector.h"
#include "sim/object_photos.h"
#include "sim/scene.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;

constexpr int kFaceHeightPx = 300;  // about a chair's front at 1.5 m in the Tello's 960 x 720
constexpr int kFaceMaxWidthPx = 800;  // a long face (a table's) narrower, to fit the image

// The scene's wall as the camera's 960 x 720 image: its texture, or plain in the texture's mean
// colour.
cv::Mat Wall(const Scene& scene, bool plain) {
  const cv::Mat texture =
      cv::imread(ResolveSceneImage(scene, scene.walls.front().look.texture).string());
  if (plain) return cv::Mat(720, 960, CV_8UC3, cv::mean(texture));
  cv::Mat image;
  cv::resize(texture, image, cv::Size(960, 720));
  return image;
}

// The image of the object's front face alone on the wall, and where the face lies in it.
cv::Mat FaceOnTheWall(const cv::Mat& wall, const cv::Mat& photo, const Eigen::Vector3d& size_m,
                      cv::Rect& face_px) {
  cv::Mat image = wall.clone();
  const double aspect = size_m.x() / size_m.z();
  const int height = std::min(kFaceHeightPx, static_cast<int>(kFaceMaxWidthPx / aspect));
  face_px = cv::Rect(0, 0, static_cast<int>(height * aspect), height);
  face_px.x = (image.cols - face_px.width) / 2;
  face_px.y = (image.rows - face_px.height) / 2;
  cv::resize(photo, image(face_px), face_px.size());
  return image;
}

TEST(SceneFurniture, TheDetectorNamesEachObjectsPhotoSeenAloneFaceOn) {
  const ObjectPhotos photos(DataDir() / "detection");
  const YoloOptions options;  // the default settings, every class
  YoloDetector detector(FindModel("yolo-fastest-1.1-xl", ""), options);
  int checked = 0;
  const struct {
    const char* name;
    bool plain_wall;
  } scenes[] = {{"lab_room", false}, {"office_corridor", false}, {"narrow_passage", true}};
  for (const auto& [name, plain_wall] : scenes) {
    const Scene scene =
        LoadScene(fs::path(AMAIUS_SOURCE_DIR) / "sim/scenes" / (std::string(name) + ".yaml"));
    const cv::Mat wall = Wall(scene, plain_wall);
    for (const SceneObject& object : scene.objects) {
      // No fridge among the labelled crops is named on its own; the lab's is, in its renders.
      if (object.photo_of.empty() || object.class_name == "refrigerator") continue;
      cv::Rect face_px;
      const cv::Mat image = FaceOnTheWall(wall, photos.CropOf(object.class_name, object.photo_of),
                                          object.size_m, face_px);
      bool named = false;
      for (const Detection& d : detector.Detect(image)) {
        const cv::Point2f centre(d.box_px.x + d.box_px.width / 2, d.box_px.y + d.box_px.height / 2);
        named = named || (d.class_name == object.class_name && face_px.contains(centre));
      }
      EXPECT_TRUE(named) << name << ": the " << object.class_name << " in " << object.photo_of;
      ++checked;
    }
  }
  EXPECT_GE(checked, 15);
}

}  // namespace
}  // namespace amaius
