// Minimum-cost assignment (the Hungarian method, Kuhn-Munkres, O(n^3) with potentials).
#pragma once

#include <vector>

namespace amaius {

// cost[i][j] for row i and column j (rows and columns may differ in number). Returns for each
// row the assigned column or -1; every assignment of the smaller side is made.
std::vector<int> AssignMinimumCost(const std::vector<std::vector<double>>& cost);

}  // namespace amaius
