#include "mapping/skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <vector>

namespace amaius {
namespace {

// The eight neighbours of (x, y), clockwise from north.
const std::array<cv::Point, 8> kAround = {cv::Point{0, -1}, {1, -1}, {1, 0},  {1, 1},
                                          {0, 1},           {-1, 1}, {-1, 0}, {-1, -1}};

bool OnAxis(const cv::Mat1b& image, cv::Point q) {
  return q.x >= 0 && q.y >= 0 && q.x < image.cols && q.y < image.rows && image(q) != 0;
}

struct Around {
  std::array<int, 8> set{};  // 1 where the neighbour is on the axis
  int neighbours = 0;
  int transitions = 0;  // off-to-on steps round the ring: the separate runs of neighbours
};

Around AroundOf(const cv::Mat1b& image, cv::Point at) {
  Around a;
  for (size_t i = 0; i < kAround.size(); ++i) {
    a.set[i] = OnAxis(image, at + kAround[i]) ? 1 : 0;
    a.neighbours += a.set[i];
  }
  for (size_t i = 0; i < kAround.size(); ++i)
    a.transitions += (!a.set[i] && a.set[(i + 1) % kAround.size()]) ? 1 : 0;
  return a;
}

std::vector<cv::Point> NeighboursOnAxis(const cv::Mat1b& image, cv::Point at) {
  std::vector<cv::Point> on;
  for (const cv::Point& step : kAround)
    if (OnAxis(image, at + step)) on.push_back(at + step);
  return on;
}

// Whether the cell's two to four neighbours on the axis touch one another in one piece, so that
// the axis stays joined without it.
bool Redundant(const cv::Mat1b& image, cv::Point at) {
  const std::vector<cv::Point> on = NeighboursOnAxis(image, at);
  if (on.size() < 2 || on.size() > 4) return false;
  std::vector<char> joined(on.size(), 0);
  joined[0] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (size_t i = 0; i < on.size(); ++i) {
      for (size_t j = 0; j < on.size(); ++j) {
        if (joined[i] && !joined[j] && std::abs(on[i].x - on[j].x) <= 1 &&
            std::abs(on[i].y - on[j].y) <= 1) {
          joined[j] = 1;
          grew = true;
        }
      }
    }
  }
  return std::all_of(joined.begin(), joined.end(), [](char j) { return j != 0; });
}

// Removes the cells of a staircase two cells thick (where the axis runs obliquely, or where
// pruning left a corner), so that along the axis each cell has two neighbours, at a tip one,
// at a fork three or more.
void ThinToOneCell(cv::Mat1b& image) {
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) {
        if (image(y, x) && Redundant(image, {x, y})) {
          image(y, x) = 0;
          changed = true;
        }
      }
    }
  }
}

}  // namespace

cv::Mat1b Skeleton(const cv::Mat1b& mask) {
  cv::Mat1b image = (mask > 0) / 255;
  cv::copyMakeBorder(image, image, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  std::vector<cv::Point> remove;
  for (bool changed = true; changed;) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      remove.clear();
      for (int y = 1; y < image.rows - 1; ++y) {
        for (int x = 1; x < image.cols - 1; ++x) {
          if (!image(y, x)) continue;
          const Around a = AroundOf(image, {x, y});
          const std::array<int, 8>& p = a.set;  // p2..p9 of the method
          if (a.neighbours < 2 || a.neighbours > 6 || a.transitions != 1) continue;
          if (pass == 0 && ((p[0] && p[2] && p[4]) || (p[2] && p[4] && p[6]))) continue;
          if (pass == 1 && ((p[0] && p[2] && p[6]) || (p[0] && p[4] && p[6]))) continue;
          remove.emplace_back(x, y);
        }
      }
      for (const cv::Point& q : remove) image(q) = 0;
      changed = changed || !remove.empty();
    }
  }
  cv::Mat1b axis = image(cv::Rect(1, 1, mask.cols, mask.rows)) * 255;
  ThinToOneCell(axis);
  return axis;
}

namespace {

// The walk from a tip along the axis while the clearance keeps above the wedge's line, up to the
// first cell with more than one way on: a fork.
struct TipWalk {
  std::vector<cv::Point> cells;
  std::vector<double> along_m;  // from the tip
  double peak_m = 0;            // the clearance's highest
  bool forked = false;          // it ended at a fork (its last cell)
};

TipWalk WalkFromTip(const cv::Mat1b& axis, const cv::Mat1f& clearance_m, cv::Point tip,
                    double cell_m, double wedge_slope, double tolerance_m) {
  TipWalk walk{{tip}, {0}, clearance_m(tip), false};
  while (true) {
    std::vector<cv::Point> next = NeighboursOnAxis(axis, walk.cells.back());
    if (walk.cells.size() > 1) std::erase(next, walk.cells[walk.cells.size() - 2]);
    walk.forked = next.size() > 1;
    if (next.size() != 1) return walk;
    const cv::Point step = next[0] - walk.cells.back();
    const double s_m = walk.along_m.back() + cell_m * std::hypot(step.x, step.y);
    const double c = clearance_m(next[0]);
    if (c - clearance_m(tip) < wedge_slope * s_m - tolerance_m) return walk;
    walk.cells.push_back(next[0]);
    walk.along_m.push_back(s_m);
    walk.peak_m = std::max(walk.peak_m, c);
  }
}

// How many of the walk's cells, from the tip, are spur: up to where the clearance reaches its
// peak, where it joins a way; or all but the fork it reached, where that lies within the fork's
// clearance (a twig, however flat, or the stub a spur would leave to keep the fork a fork).
size_t SpurCells(const TipWalk& walk, const cv::Mat1f& clearance_m, double tolerance_m) {
  const double fork_clearance_m = clearance_m(walk.cells.back());
  if (walk.forked && walk.along_m.back() <= fork_clearance_m) return walk.cells.size() - 1;
  if (walk.peak_m - clearance_m(walk.cells.front()) < 2 * tolerance_m) return 0;
  size_t end = 0;
  while (end < walk.cells.size() && clearance_m(walk.cells[end]) < walk.peak_m - tolerance_m) ++end;
  const size_t last = std::min(end, walk.cells.size() - 1);
  if (walk.forked && walk.along_m.back() - walk.along_m[last] <= fork_clearance_m)
    return walk.cells.size() - 1;
  return end;
}

}  // namespace

void PruneSpurs(cv::Mat1b& axis, const cv::Mat1f& clearance_m, double cell_m, double wedge_slope) {
  const double tolerance_m = cell_m;  // the clearance's noise on a ragged grid
  for (bool changed = true; changed;) {
    changed = false;
    ThinToOneCell(axis);
    for (int y = 0; y < axis.rows; ++y) {
      for (int x = 0; x < axis.cols; ++x) {
        const cv::Point tip{x, y};
        if (!axis(tip)) continue;
        const size_t ways = NeighboursOnAxis(axis, tip).size();
        if (ways == 0) {  // a cell on its own
          axis(tip) = 0;
          changed = true;
        }
        if (ways != 1) continue;
        const TipWalk walk = WalkFromTip(axis, clearance_m, tip, cell_m, wedge_slope, tolerance_m);
        const size_t spur = SpurCells(walk, clearance_m, tolerance_m);
        for (size_t i = 0; i < spur; ++i) axis(walk.cells[i]) = 0;
        changed = changed || spur > 0;
      }
    }
  }
}

}  // namespace amaius
