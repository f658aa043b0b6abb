#include "core/hungarian.h"

#include <algorithm>
#include <cstddef>
#include <limits>

namespace amaius {

std::vector<int> AssignMinimumCost(const std::vector<std::vector<double>>& cost) {
  const size_t rows = cost.size();
  const size_t columns = rows == 0 ? 0 : cost[0].size();
  if (rows == 0 || columns == 0) return std::vector<int>(rows, -1);
  // Square it with zero-cost dummies; work 1-based as in the classic formulation.
  const size_t n = std::max(rows, columns);
  auto at = [&](size_t i, size_t j) { return i < rows && j < columns ? cost[i][j] : 0.0; };
  const double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0);
  std::vector<size_t> match(n + 1, 0), way(n + 1, 0);  // match[column] = row
  for (size_t i = 1; i <= n; ++i) {
    match[0] = i;
    size_t j0 = 0;
    std::vector<double> minimum(n + 1, kInfinity);
    std::vector<bool> used(n + 1, false);
    do {
      used[j0] = true;
      const size_t i0 = match[j0];
      double delta = kInfinity;
      size_t j1 = 0;
      for (size_t j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double reduced = at(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < minimum[j]) {
          minimum[j] = reduced;
          way[j] = j0;
        }
        if (minimum[j] < delta) {
          delta = minimum[j];
          j1 = j;
        }
      }
      for (size_t j = 0; j <= n; ++j) {
        if (used[j]) {
          u[match[j]] += delta;
          v[j] -= delta;
        } else {
          minimum[j] -= delta;
        }
      }
      j0 = j1;
    } while (match[j0] != 0);
    do {
      const size_t j1 = way[j0];
      match[j0] = match[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> assignment(rows, -1);
  for (size_t j = 1; j <= n; ++j) {
    if (match[j] >= 1 && match[j] <= rows && j <= columns) assignment[match[j] - 1] = static_cast<int>(j - 1);
  }
  return assignment;
}

}  // namespace amaius
