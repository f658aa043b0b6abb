// FAST corners of one pyramid level, cell by cell: each cell keeps its corners at a first
// threshold, and a cell without any keeps its corners at a lower one, so low-contrast regions
// still get features (ORB-SLAM's rule).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace amaius::slam {

struct CellCornerSettings {
  int cell_px = 30;
  int threshold = 20;     // first choice in each cell
  int min_threshold = 7;  // taken where a cell has nothing at threshold
  bool operator==(const CellCornerSettings&) const = default;
};

struct CellCorners {
  std::vector<cv::KeyPoint> corners;  // raster order, as cv::FAST gives them
  double weak_share = 0;              // of the cells, those without a corner at threshold
};

// Two searches find the same corners, bit for bit. Whole image: one FAST at min_threshold,
// the weaker corners dropped from cells that have strong ones. Weak cells only: one FAST at
// threshold, then min_threshold only on the runs of cells left without a corner (and the 4 px
// round them its corner test and non-maximum suppression look at): cheaper where most cells
// have strong corners, dearer where few do.
CellCorners FindCellCorners(const cv::Mat& image, const CellCornerSettings& settings,
                            bool search_weak_cells_only);

}  // namespace amaius::slam
