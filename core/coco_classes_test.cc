#include "core/coco_classes.h"

#include <gtest/gtest.h>

namespace amaius {
namespace {

TEST(CocoClasses, HasEightyNamesInDarknetOrder) {
  ASSERT_EQ(CocoClassNames().size(), 80u);
  EXPECT_EQ(CocoClassId("person"), 0);
  EXPECT_EQ(CocoClassId("bicycle"), 1);
  EXPECT_EQ(CocoClassId("dog"), 16);
  EXPECT_EQ(CocoClassId("chair"), 56);
  EXPECT_EQ(CocoClassId("toothbrush"), 79);
  EXPECT_EQ(CocoClassId("door"), std::nullopt);
}

TEST(CocoClasses, AcceptsDarknetSpellings) {
  EXPECT_EQ(CocoClassId("sofa"), CocoClassId("couch"));
  EXPECT_EQ(CocoClassId("tvmonitor"), CocoClassId("tv"));
  EXPECT_EQ(CocoClassId("motorbike"), 3);
}

TEST(CocoClasses, ObstaclesAreSixteenCocoClasses) {
  ASSERT_EQ(DefaultObstacleClasses().size(), 16u);
  for (const auto& name : DefaultObstacleClasses()) EXPECT_TRUE(CocoClassId(name)) << name;
}

}  // namespace
}  // namespace amaius
