// The floor plan as a 2D grid (default 5 cm cells): occupied where map points stand between
// the floor clearance and the headroom (less those the cameras saw through at their height) or
// an object's footprint lies, free where the camera saw across (rays from each camera to the
// points it saw), unknown elsewhere; with the
// clearance (distance to the nearest occupied cell) of every cell. Also the obstacles at full
// precision, for measuring widths: the map points in the band and the object footprints,
// each tagged with the object it belongs to (-1: structure). Widths follow the points where an
// object has enough of them, its footprint where it has not.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "core/settings.h"
#include "mapping/floor_plane.h"
#include "mapping/object_volume.h"
#include "mapping/observation.h"

namespace amaius {

enum CellState : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct ObstaclePoint {
  Eigen::Vector2d xy_m;
  int object = -1;
};

struct OccupancyGrid {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // world position of cell (0, 0)'s corner
  double cell_m = 0.05;
  cv::Mat1b state;        // CellState; row = y, column = x
  cv::Mat1i object;       // object whose footprint or points occupy the cell, -1 none
  cv::Mat1f clearance_m;  // distance from the cell centre to the nearest occupied cell centre
  std::vector<ObstaclePoint> obstacle_points;
  std::vector<int> point_objects;                // the object each input point belongs to, -1 none
  std::vector<std::vector<int>> points_in_cell;  // obstacle_points by cell (y * width + x)
  std::vector<ObjectVolume> objects;             // obstacles (underside below the headroom)
  // Those with too few map points of their own to measure by: rays stop at their footprint.
  std::vector<ObjectVolume> measured_by_footprint;

  int width() const { return state.cols; }
  int height() const { return state.rows; }
  Eigen::Vector2i CellOf(const Eigen::Vector2d& xy_m) const;
  Eigen::Vector2d CentreOf(int x, int y) const;
  bool Inside(const Eigen::Vector2i& cell) const {
    return cell.x() >= 0 && cell.y() >= 0 && cell.x() < width() && cell.y() < height();
  }
  // The point lies on the grid (the grid leaves out the farthest few map points).
  bool Covers(const Eigen::Vector2d& xy_m) const {
    const Eigen::Vector2d cells = (xy_m - origin_m) / cell_m;
    return cells.x() >= 0 && cells.y() >= 0 && cells.x() < width() && cells.y() < height();
  }
};

// Where a camera stood and the points it saw, in the world frame: the free space it saw across.
struct FloorView {
  Eigen::Vector3d camera_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> seen_m;
};

// A view of at most max_points of the observation's points, evenly spread.
FloorView FloorViewOf(const MapObservation& observation, size_t max_points);

struct GridInput {
  std::vector<Eigen::Vector3d> points_world;  // the final map points
  std::vector<uint64_t> point_ids;            // same order (empty: points belong by position)
  std::vector<FloorView> views;
  std::vector<ObjectVolume> objects;
  FloorPlane floor;
};

OccupancyGrid BuildOccupancyGrid(const GridInput& input, const MappingSettings& settings);

// The same grid without one object (for the width gained by moving it).
OccupancyGrid WithoutObject(const OccupancyGrid& grid, int object);

// Distance from origin along unit direction to the first obstacle, at most max_m.
struct RayHit {
  double distance_m = 0;
  int object = -1;  // what it hit: an object id or -1 (structure or nothing)
};
RayHit CastRay(const OccupancyGrid& grid, const Eigen::Vector2d& origin_m,
               const Eigen::Vector2d& direction, double max_m);

}  // namespace amaius
