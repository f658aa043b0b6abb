#include "slam/cell_corners.h"

#include <algorithm>
#include <opencv2/features2d.hpp>

namespace amaius::slam {
namespace {

class CellGrid {
 public:
  CellGrid(cv::Size size, int cell_px)
      : cell_px_(cell_px),
        columns_((size.width + cell_px - 1) / cell_px),
        rows_((size.height + cell_px - 1) / cell_px),
        strong_(static_cast<size_t>(columns_ * rows_), 0) {}
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  char& strong(int row, int column) {
    return strong_[static_cast<size_t>(row * columns_ + column)];
  }
  char& strong(const cv::KeyPoint& kp) {
    return strong(static_cast<int>(kp.pt.y) / cell_px_, static_cast<int>(kp.pt.x) / cell_px_);
  }
  double WeakShare() const {
    return strong_.empty() ? 0
                           : static_cast<double>(std::count(strong_.begin(), strong_.end(), 0)) /
                                 static_cast<double>(strong_.size());
  }

 private:
  int cell_px_, columns_, rows_;
  std::vector<char> strong_;
};

CellCorners SearchWholeImage(const cv::Mat& image, const CellCornerSettings& settings) {
  std::vector<cv::KeyPoint> corners;
  cv::FAST(image, corners, settings.min_threshold, true);
  CellGrid grid(image.size(), settings.cell_px);
  for (const cv::KeyPoint& kp : corners)
    if (kp.response >= settings.threshold) grid.strong(kp) = 1;
  CellCorners out;
  out.corners.reserve(corners.size());
  for (const cv::KeyPoint& kp : corners)
    if (!grid.strong(kp) || kp.response >= settings.threshold) out.corners.push_back(kp);
  out.weak_share = grid.WeakShare();
  return out;
}

CellCorners SearchWeakCellsOnly(const cv::Mat& image, const CellCornerSettings& settings) {
  CellCorners out;
  cv::FAST(image, out.corners, settings.threshold, true);
  CellGrid grid(image.size(), settings.cell_px);
  for (const cv::KeyPoint& kp : out.corners) grid.strong(kp) = 1;
  out.weak_share = grid.WeakShare();
  constexpr int kFastReachPx = 4;  // the corner test's 3 px circle and the suppression's 1 px
  const int cell = settings.cell_px;
  const cv::Rect whole(0, 0, image.cols, image.rows);
  std::vector<cv::KeyPoint> weak;
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.columns(); ++c) {
      if (grid.strong(r, c)) continue;
      const int first = c;
      while (c + 1 < grid.columns() && !grid.strong(r, c + 1)) ++c;
      const cv::Rect run = cv::Rect(first * cell, r * cell, (c + 1 - first) * cell, cell) & whole;
      const cv::Rect searched =
          cv::Rect(run.x - kFastReachPx, run.y - kFastReachPx, run.width + 2 * kFastReachPx,
                   run.height + 2 * kFastReachPx) &
          whole;
      weak.clear();
      cv::FAST(image(searched), weak, settings.min_threshold, true);
      for (cv::KeyPoint kp : weak) {
        kp.pt += cv::Point2f(static_cast<float>(searched.x), static_cast<float>(searched.y));
        if (run.contains(cv::Point(static_cast<int>(kp.pt.x), static_cast<int>(kp.pt.y))))
          out.corners.push_back(kp);
      }
    }
  }
  std::sort(out.corners.begin(), out.corners.end(),
            [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
              return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;
            });
  return out;
}

}  // namespace

CellCorners FindCellCorners(const cv::Mat& image, const CellCornerSettings& settings,
                            bool search_weak_cells_only) {
  return search_weak_cells_only ? SearchWeakCellsOnly(image, settings)
                                : SearchWholeImage(image, settings);
}

}  // namespace amaius::slam
