#include "core/hungarian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace amaius {
namespace {

double Total(const std::vector<std::vector<double>>& cost, const std::vector<int>& assignment) {
  double total = 0;
  for (size_t i = 0; i < assignment.size(); ++i) {
    if (assignment[i] >= 0) total += cost[i][static_cast<size_t>(assignment[i])];
  }
  return total;
}

TEST(Hungarian, FindsTheOptimumThatGreedyMisses) {
  // Greedy takes (0,0) = 1 and then pays 10; the optimum is 2 + 3.
  const std::vector<std::vector<double>> cost = {{1, 2}, {3, 10}};
  EXPECT_EQ(AssignMinimumCost(cost), (std::vector<int>{1, 0}));
}

TEST(Hungarian, MatchesBruteForceOnRandomSquares) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0, 10);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::vector<double>> cost(5, std::vector<double>(5));
    for (auto& row : cost) for (double& c : row) c = uniform(rng);
    std::vector<int> permutation(5);
    std::iota(permutation.begin(), permutation.end(), 0);
    double best = 1e18;
    do best = std::min(best, Total(cost, permutation));
    while (std::next_permutation(permutation.begin(), permutation.end()));
    EXPECT_NEAR(Total(cost, AssignMinimumCost(cost)), best, 1e-9);
  }
}

TEST(Hungarian, RectangularLeavesTheExtraRowsUnassigned) {
  const std::vector<std::vector<double>> cost = {{5}, {1}, {3}};
  EXPECT_EQ(AssignMinimumCost(cost), (std::vector<int>{-1, 0, -1}));
  const std::vector<std::vector<double>> wide = {{4, 1, 3}};
  EXPECT_EQ(AssignMinimumCost(wide), (std::vector<int>{1}));
  EXPECT_TRUE(AssignMinimumCost({}).empty());
}

}  // namespace
}  // namespace amaius
