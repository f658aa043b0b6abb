#include "sim/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/config_reader.h"
#include "sim/scene_mesh.h"

namespace amaius {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(Scene, BuiltInScenesLoadAndBuild) {
  const ObjectPhotos photos(DataDir() / "detection");
  for (const char* name : {"office_corridor", "lab_room", "narrow_passage"}) {
    const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/" + name + ".yaml");
    EXPECT_EQ(scene.name, name);
    EXPECT_FALSE(scene.objects.empty());
    EXPECT_FALSE(scene.flight.empty());
    const Mesh mesh = BuildSceneMesh(scene, photos);
    EXPECT_GT(mesh.triangles.size(), 20u);
    for (const Triangle& t : mesh.triangles) ASSERT_LT(static_cast<size_t>(t.material), mesh.materials.size());
  }
}

TEST(Scene, FurnitureWearsPhotosOfItsClass) {
  const ObjectPhotos photos(DataDir() / "detection");
  for (const char* name : {"chair", "dining table", "potted plant", "couch", "tv", "refrigerator",
                           "bench", "backpack", "sink"}) {
    EXPECT_GT(photos.CropCount(name), 0u) << name;
    EXPECT_FALSE(photos.Crop(name, 0).empty()) << name;
  }
}

TEST(Scene, AnObjectCanWearTheLargestBoxOfItsClassInANamedPhoto) {
  const ObjectPhotos photos(DataDir() / "detection");
  // 2007_000713.jpg shows a couch (460 x 297 px) and, smaller, a chair.
  const cv::Mat couch = photos.CropOf("couch", "2007_000713.jpg");
  EXPECT_EQ(couch.size(), cv::Size(460, 297));
  const cv::Mat chair = photos.CropOf("chair", "2007_000713.jpg");
  EXPECT_FALSE(chair.empty());
  EXPECT_LT(chair.total(), couch.total());
  EXPECT_TRUE(photos.CropOf("couch", "2007_000727.jpg").empty());  // a photo with no couch

  const fs::path path = fs::temp_directory_path() / "amaius_photo_of_scene.yaml";
  std::ofstream(path)
      << "name: x\nfloor_m: [[0, 0], [3, 0], [3, 3], [0, 3]]\n"
         "floor: {texture: gimp_patterns/paper.png}\nceiling: {texture: gimp_patterns/paper.png}\n"
         "objects:\n  - {class: couch, position_m: [1, 1], photo_of: 2007_000727.jpg}\n"
         "flight:\n  - {position_m: [2, 2, 1]}\n";
  const Scene scene = LoadScene(path);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.objects[0].photo_of, "2007_000727.jpg");
  try {
    BuildSceneMesh(scene, photos);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("no labelled couch in a detection photo named 2007_000727.jpg"));
  }
}

TEST(Scene, ErrorsNameTheFileLineAndKey) {
  const fs::path path = fs::temp_directory_path() / "amaius_bad_scene.yaml";
  std::ofstream(path) << "name: x\nfloor_m: [[0, 0], [1, 0], [1, 1]]\n"
                         "objects:\n  - {class: chair, size_m: [1, 2]}\n"
                         "flight:\n  - {position_m: [0, 0, 1], sped_m_s: 2}\n";
  try {
    LoadScene(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("amaius_bad_scene.yaml:4: objects[0].size_m: expected a list of 3"));
    EXPECT_THAT(e.what(), HasSubstr(":6: unknown key 'flight[0].sped_m_s'"));
  }
}

TEST(Scene, TriangulatesAnLShapedFloor) {
  const std::vector<Eigen::Vector2d> l_shape = {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}};
  const std::vector<int> indices = TriangulatePolygon(l_shape);
  ASSERT_EQ(indices.size(), 3u * 4);
  double area = 0;
  for (size_t i = 0; i < indices.size(); i += 3) {
    const Eigen::Vector2d a = l_shape[static_cast<size_t>(indices[i])];
    const Eigen::Vector2d b = l_shape[static_cast<size_t>(indices[i + 1])];
    const Eigen::Vector2d c = l_shape[static_cast<size_t>(indices[i + 2])];
    area += 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  }
  EXPECT_NEAR(area, 4 + 2, 1e-12);
}

}  // namespace
}  // namespace amaius
