// A uniform grid over the floor plan that finds the items whose footprint may touch a region:
// each item sits in every cell its bounding rectangle covers. Keeps refinement linear in the
// number of volumes instead of quadratic.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace amaius {

class SpatialGrid {
 public:
  explicit SpatialGrid(double cell_m) : cell_m_(cell_m) {}

  void Insert(int item, const Eigen::Vector2d& low_m, const Eigen::Vector2d& high_m) {
    ForCells(low_m, high_m, [&](int64_t key) { cells_[key].push_back(item); });
  }
  void Remove(int item, const Eigen::Vector2d& low_m, const Eigen::Vector2d& high_m) {
    ForCells(low_m, high_m, [&](int64_t key) {
      auto& items = cells_[key];
      for (size_t i = 0; i < items.size(); ++i) {
        if (items[i] == item) {
          items[i] = items.back();
          items.pop_back();
          break;
        }
      }
    });
  }
  // Items in the cells the rectangle covers, each once, in no particular order; seen is a
  // scratch buffer indexed by item.
  void Query(const Eigen::Vector2d& low_m, const Eigen::Vector2d& high_m, std::vector<int>& out,
             std::vector<char>& seen) const {
    out.clear();
    ForCells(low_m, high_m, [&](int64_t key) {
      const auto found = cells_.find(key);
      if (found == cells_.end()) return;
      for (int item : found->second) {
        if (static_cast<size_t>(item) >= seen.size()) seen.resize(static_cast<size_t>(item) + 1, 0);
        if (!seen[static_cast<size_t>(item)]) {
          seen[static_cast<size_t>(item)] = 1;
          out.push_back(item);
        }
      }
    });
    for (int item : out) seen[static_cast<size_t>(item)] = 0;
  }

 private:
  template <typename F>
  void ForCells(const Eigen::Vector2d& low_m, const Eigen::Vector2d& high_m, F&& f) const {
    const auto lx = static_cast<int64_t>(std::floor(low_m.x() / cell_m_));
    const auto ly = static_cast<int64_t>(std::floor(low_m.y() / cell_m_));
    const auto hx = static_cast<int64_t>(std::floor(high_m.x() / cell_m_));
    const auto hy = static_cast<int64_t>(std::floor(high_m.y() / cell_m_));
    for (int64_t x = lx; x <= hx; ++x) {
      for (int64_t y = ly; y <= hy; ++y) f((x << 32) ^ (y & 0xffffffff));
    }
  }

  double cell_m_;
  std::unordered_map<int64_t, std::vector<int>> cells_;
};

}  // namespace amaius
