#include "sim/passage_geometry.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

Scene Load(const std::string& name) {
  return LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/" + name + ".yaml");
}

TEST(PassageGeometry, TheChairsNarrowThePassageBelowAnAdaPinch) {
  const Scene scene = Load("narrow_passage");
  ASSERT_EQ(scene.passages.size(), 1u);
  const PassageTruth truth = MeasurePassage(scene, scene.passages[0]);
  EXPECT_NEAR(truth.clear_width_m, 0.75, 1e-6);
  EXPECT_LT(truth.clear_width_m, 0.815);
  EXPECT_GE(truth.narrowest_m.x(), 2.95 - 0.011);  // by the first chair, as deep as the second
  EXPECT_LE(truth.narrowest_m.x(), 3.45 + 0.011);
  EXPECT_EQ(truth.limiting_objects, std::vector<int>{0});
}

TEST(PassageGeometry, TheOfficeCorridorIsNarrowedByItsTable) {
  const Scene scene = Load("office_corridor");
  const PassageTruth truth = MeasurePassage(scene, scene.passages[0]);
  EXPECT_NEAR(truth.clear_width_m, 2.2 - 0.75, 1e-6);  // the table reaches 0.75 m into 2.2 m
  EXPECT_EQ(truth.limiting_objects, std::vector<int>{2});
}

TEST(PassageGeometry, ObjectsAboveHeadroomDoNotCount) {
  Scene scene = Load("narrow_passage");
  for (SceneObject& object : scene.objects) object.bottom_m = 2.1;
  EXPECT_NEAR(MeasurePassage(scene, scene.passages[0]).clear_width_m, 1.2, 1e-6);
}

}  // namespace
}  // namespace amaius
