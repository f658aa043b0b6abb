#include "core/umeyama.h"

#include <gtest/gtest.h>

#include <random>

namespace amaius {
namespace {

std::vector<Eigen::Vector3d> RandomPoints(int count, std::mt19937& rng) {
  std::normal_distribution<double> normal(0, 2);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) points.emplace_back(normal(rng), normal(rng), normal(rng));
  return points;
}

TEST(Umeyama, RecoversAKnownSimilarityExactly) {
  std::mt19937 rng(11);
  const auto source = RandomPoints(50, rng);
  Similarity3 truth;
  truth.scale = 2.37;
  truth.rotation = Eigen::AngleAxisd(0.83, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  truth.translation = Eigen::Vector3d(-3.1, 0.4, 12.0);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(truth * p);

  const auto estimate = AlignUmeyama(source, target, true);
  ASSERT_TRUE(estimate);
  EXPECT_NEAR(estimate->scale, truth.scale, 1e-9);
  EXPECT_LT((estimate->rotation - truth.rotation).norm(), 1e-9);
  EXPECT_LT((estimate->translation - truth.translation).norm(), 1e-9);
}

TEST(Umeyama, RigidModeKeepsUnitScale) {
  std::mt19937 rng(5);
  const auto source = RandomPoints(20, rng);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(rotation * p + Eigen::Vector3d(1, 2, 3));
  const auto estimate = AlignUmeyama(source, target, false);
  ASSERT_TRUE(estimate);
  EXPECT_DOUBLE_EQ(estimate->scale, 1.0);
  EXPECT_LT((estimate->rotation - rotation).norm(), 1e-9);
}

TEST(Umeyama, NeverReturnsAReflection) {
  std::mt19937 rng(9);
  const auto source = RandomPoints(30, rng);
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : source) mirrored.emplace_back(-p.x(), p.y(), p.z());
  const auto estimate = AlignUmeyama(source, mirrored, true);
  ASSERT_TRUE(estimate);
  EXPECT_NEAR(estimate->rotation.determinant(), 1.0, 1e-9);
}

TEST(Umeyama, DegenerateInputGivesNothing) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_FALSE(AlignUmeyama(line, line, true));
  EXPECT_FALSE(AlignUmeyama({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}, true));
}

}  // namespace
}  // namespace amaius
