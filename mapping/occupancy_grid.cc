#include "mapping/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

namespace amaius {
namespace {

constexpr double kBorderM = 0.5;
constexpr size_t kRaysPerView = 400;
constexpr double kBelongsMarginM = 0.05;  // a point this close to an object box is its
constexpr int kPointsToMeasureBy = 10;    // an object with fewer is measured by its footprint
constexpr size_t kSurfacePoints = 3;      // a ray meets a surface of this many points ...
constexpr double kSurfaceDepthM = 0.1;    // ... within this of the first
// A cell's points are ghosts (mapped where the camera saw through, as from a map placed wrong)
// where this many rays or more ran through them at their height, and that many times the rays
// that ended in or next to the cell; a ray is taken to its end less kRayEndCells, its point's
// scatter.
constexpr int kGhostMinRays = 8, kGhostRaysPerEnd = 3, kRayEndCells = 3;
constexpr double kHeightBinM = 0.1;

int HeightBit(double above_floor_m) {
  const int bin = static_cast<int>(std::floor(above_floor_m / kHeightBinM));
  return bin >= 0 && bin < 31 ? 1 << bin : 0;
}

cv::Point ToPoint(const Eigen::Vector2i& c) { return {c.x(), c.y()}; }

void ComputeClearance(OccupancyGrid& grid) {
  cv::Mat1b not_occupied = grid.state != kOccupied;
  cv::Mat distance;
  cv::distanceTransform(not_occupied, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  grid.clearance_m = distance * grid.cell_m;
}

void IndexPoints(OccupancyGrid& grid) {
  grid.points_in_cell.assign(static_cast<size_t>(grid.width() * grid.height()), {});
  for (size_t i = 0; i < grid.obstacle_points.size(); ++i) {
    const Eigen::Vector2i c = grid.CellOf(grid.obstacle_points[i].xy_m);
    grid.points_in_cell[static_cast<size_t>(c.y() * grid.width() + c.x())].push_back(
        static_cast<int>(i));
  }
}

void FillFootprint(OccupancyGrid& grid, const ObjectVolume& object) {
  std::vector<cv::Point> polygon;
  for (const Eigen::Vector2d& c : object.box.FootprintCorners())
    polygon.push_back(ToPoint(grid.CellOf(c)));
  cv::Mat1b mask = cv::Mat1b::zeros(grid.state.size());
  cv::fillConvexPoly(mask, polygon, 255);
  grid.state.setTo(kOccupied, mask);
  grid.object.setTo(object.id, mask);
}

// The plan the grid covers: where the cameras were and the map points they saw, less points
// more than kOutlierM beyond the 1st to 99th percentile box (a few wild points must not make the
// grid kilometres wide), and at most kMaxSideM a side around the cameras' centre.
std::pair<Eigen::Vector2d, Eigen::Vector2d> GridBounds(const GridInput& input) {
  constexpr double kTrimShare = 0.01, kOutlierM = 2, kMaxSideM = 200;
  Eigen::Vector2d low = Eigen::Vector2d::Constant(1e300), high = -low;
  if (!input.points_world.empty()) {
    Eigen::Vector2d trimmed_low, trimmed_high;
    std::vector<double> values(input.points_world.size());
    for (int axis = 0; axis < 2; ++axis) {
      for (size_t i = 0; i < values.size(); ++i) values[i] = input.points_world[i][axis];
      const auto at = [&](double q) {
        const auto nth = values.begin() +
                         static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
        std::nth_element(values.begin(), nth, values.end());
        return *nth;
      };
      trimmed_low[axis] = at(kTrimShare) - kOutlierM;
      trimmed_high[axis] = at(1 - kTrimShare) + kOutlierM;
    }
    for (const Eigen::Vector3d& p : input.points_world) {
      const Eigen::Vector2d xy = p.head<2>();
      if ((xy.array() < trimmed_low.array()).any() || (xy.array() > trimmed_high.array()).any())
        continue;
      low = low.cwiseMin(xy);
      high = high.cwiseMax(xy);
    }
  }
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const FloorView& view : input.views) {
    const Eigen::Vector2d camera_m = view.camera_m.head<2>();
    low = low.cwiseMin(camera_m);
    high = high.cwiseMax(camera_m);
    centre += camera_m / static_cast<double>(input.views.size());
  }
  if (low.x() > high.x()) return {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  if (input.views.empty()) centre = (low + high) / 2;
  const Eigen::Vector2d half = Eigen::Vector2d::Constant(kMaxSideM / 2);
  return {low.cwiseMax(centre - half), high.cwiseMin(centre + half)};
}

}  // namespace

Eigen::Vector2i OccupancyGrid::CellOf(const Eigen::Vector2d& xy_m) const {
  return {static_cast<int>(std::floor((xy_m.x() - origin_m.x()) / cell_m)),
          static_cast<int>(std::floor((xy_m.y() - origin_m.y()) / cell_m))};
}

Eigen::Vector2d OccupancyGrid::CentreOf(int x, int y) const {
  return origin_m + Eigen::Vector2d(x + 0.5, y + 0.5) * cell_m;
}

FloorView FloorViewOf(const MapObservation& observation, size_t max_points) {
  FloorView view;
  view.camera_m = observation.world_from_cam.translation();
  const size_t step =
      std::max<size_t>(1, observation.points.size() / std::max<size_t>(1, max_points));
  view.seen_m.reserve(observation.points.size() / step + 1);
  for (size_t i = 0; i < observation.points.size(); i += step)
    view.seen_m.push_back(observation.points[i].position_world.cast<float>());
  return view;
}

OccupancyGrid BuildOccupancyGrid(const GridInput& input, const MappingSettings& settings) {
  OccupancyGrid grid;
  grid.cell_m = settings.cell_m;
  auto [low, high] = GridBounds(input);
  grid.origin_m = low.array() - kBorderM;
  const Eigen::Vector2d extent = high - low;
  const int width = static_cast<int>(std::ceil((extent.x() + 2 * kBorderM) / grid.cell_m));
  const int height = static_cast<int>(std::ceil((extent.y() + 2 * kBorderM) / grid.cell_m));
  grid.state = cv::Mat1b(height, width, static_cast<uint8_t>(kUnknown));
  grid.object = cv::Mat1i(height, width, -1);

  for (const ObjectVolume& object : input.objects) {
    if (object.box.Bottom() - input.floor.HeightAt(object.box.centre_m.head<2>()) <
        settings.headroom_m) {
      grid.objects.push_back(object);
    }
  }
  // The map points in the obstacle band, each with the object it belongs to: the one whose
  // views it was seen in, else the one it lies in.
  std::unordered_map<uint64_t, int> owner;
  for (const ObjectVolume& o : grid.objects) {
    for (uint64_t id : o.point_ids) owner.emplace(id, o.id);
  }
  grid.point_objects.assign(input.points_world.size(), -1);
  std::vector<BoxMembership> near_object;
  for (const ObjectVolume& o : grid.objects) near_object.emplace_back(o.box, kBelongsMarginM);
  std::vector<size_t> in_band;
  cv::Mat1i heights = cv::Mat1i::zeros(height, width);  // bit k: a point kHeightBinM * k up
  for (size_t i = 0; i < input.points_world.size(); ++i) {
    const Eigen::Vector3d& p = input.points_world[i];
    int& object = grid.point_objects[i];
    if (i < input.point_ids.size()) {
      if (const auto found = owner.find(input.point_ids[i]); found != owner.end())
        object = found->second;
    }
    for (size_t k = 0; k < grid.objects.size() && object < 0; ++k) {
      if (near_object[k](p)) object = grid.objects[k].id;
    }
    const double above_floor = p.z() - input.floor.HeightAt(p.head<2>());
    if (above_floor < settings.floor_clearance_m || above_floor > settings.headroom_m) continue;
    if (!grid.Covers(p.head<2>())) continue;
    in_band.push_back(i);
    const Eigen::Vector2i c = grid.CellOf(p.head<2>());
    heights(c.y(), c.x()) |= HeightBit(above_floor);
  }
  // Free space: the floor plan the cameras saw across. Points that rays ran through at their
  // height, on the way to what the camera saw beyond, are not there.
  cv::Mat1b seen = cv::Mat1b::zeros(height, width);
  cv::Mat1i passed = cv::Mat1i::zeros(height, width), ended = cv::Mat1i::zeros(height, width);
  const int* heights_of = heights[0];
  int* passed_of = passed[0];
  for (const FloorView& view : input.views) {
    if (!grid.Covers(view.camera_m.head<2>())) continue;
    const cv::Point from = ToPoint(grid.CellOf(view.camera_m.head<2>()));
    const size_t step = std::max<size_t>(1, view.seen_m.size() / kRaysPerView);
    for (size_t i = 0; i < view.seen_m.size(); i += step) {
      const Eigen::Vector3d to = view.seen_m[i].cast<double>();
      if (!grid.Covers(to.head<2>())) continue;
      const cv::Point end = ToPoint(grid.CellOf(to.head<2>()));
      ++ended(end);
      cv::LineIterator line(seen, from, end, 8);
      const int short_of_end = line.count - kRayEndCells;
      for (int k = 0; k < line.count; ++k, ++line) {
        **line = 1;
        // The cell by its offset in the grids (all continuous, one row after another).
        const auto cell = static_cast<size_t>(*line - seen.data);
        const int bits = heights_of[cell];
        if (k >= short_of_end || bits == 0) continue;
        const double along = static_cast<double>(k) / std::max(1, line.count - 1);
        const double z = view.camera_m.z() + along * (to.z() - view.camera_m.z());
        const int x = static_cast<int>(cell % static_cast<size_t>(width));
        const int y = static_cast<int>(cell / static_cast<size_t>(width));
        if (bits & HeightBit(z - input.floor.HeightAt(grid.CentreOf(x, y)))) ++passed_of[cell];
      }
    }
  }
  grid.state.setTo(kFree, seen);
  // Rays that ended about a cell: a surface's points scatter over its neighbours, and rays
  // grazing it run through them.
  cv::Mat1i ended_near;
  cv::boxFilter(ended, ended_near, -1, {3, 3}, {-1, -1}, false, cv::BORDER_CONSTANT);
  // Occupied: map points in the obstacle band, then the object footprints.
  cv::Mat1i count = cv::Mat1i::zeros(height, width);
  for (size_t i : in_band) {
    const Eigen::Vector2d xy = input.points_world[i].head<2>();
    const Eigen::Vector2i c = grid.CellOf(xy);
    const int through = passed(c.y(), c.x());
    if (through >= kGhostMinRays && through >= kGhostRaysPerEnd * ended_near(c.y(), c.x()))
      continue;
    const int object = grid.point_objects[i];
    grid.obstacle_points.push_back({xy, object});
    if (++count(c.y(), c.x()) >= settings.min_points_per_cell) {
      grid.state(c.y(), c.x()) = kOccupied;
      if (object >= 0) grid.object(c.y(), c.x()) = object;
    }
  }
  // Single points do not make a cell occupied; drop them from the precise set too.
  std::erase_if(grid.obstacle_points, [&](const ObstaclePoint& p) {
    const Eigen::Vector2i c = grid.CellOf(p.xy_m);
    return grid.state(c.y(), c.x()) != kOccupied;
  });
  for (const ObjectVolume& object : grid.objects) {
    FillFootprint(grid, object);
    const auto own = std::count_if(grid.obstacle_points.begin(), grid.obstacle_points.end(),
                                   [&](const ObstaclePoint& p) { return p.object == object.id; });
    if (own < kPointsToMeasureBy) grid.measured_by_footprint.push_back(object);
  }
  IndexPoints(grid);
  ComputeClearance(grid);
  return grid;
}

OccupancyGrid WithoutObject(const OccupancyGrid& grid, int object) {
  OccupancyGrid without = grid;
  without.state = grid.state.clone();
  without.object = grid.object.clone();
  cv::Mat1b mask = grid.object == object;
  without.state.setTo(kFree, mask);
  without.object.setTo(-1, mask);
  std::erase_if(without.obstacle_points,
                [&](const ObstaclePoint& p) { return p.object == object; });
  std::erase_if(without.objects, [&](const ObjectVolume& o) { return o.id == object; });
  std::erase_if(without.measured_by_footprint,
                [&](const ObjectVolume& o) { return o.id == object; });
  // Structure points that shared a cell with the object keep it occupied.
  for (const ObstaclePoint& p : without.obstacle_points) {
    const Eigen::Vector2i c = without.CellOf(p.xy_m);
    without.state(c.y(), c.x()) = kOccupied;
  }
  IndexPoints(without);
  ComputeClearance(without);
  return without;
}

RayHit CastRay(const OccupancyGrid& grid, const Eigen::Vector2d& origin_m,
               const Eigen::Vector2d& direction, double max_m) {
  // March along the ray, taking the obstacle points within half a cell of it; kSurfacePoints or
  // more within kSurfaceDepthM of the first are a surface, which stops it at their median (a
  // stray point before a noisy face is not the face); a thin thing of fewer points at its first.
  const double tolerance = grid.cell_m / 2;
  std::vector<std::pair<double, int>> met;  // along the ray, point index
  double first_m = max_m;
  for (double s = 0; s <= max_m && s <= first_m + kSurfaceDepthM + grid.cell_m;
       s += grid.cell_m / 2) {
    const Eigen::Vector2i c = grid.CellOf(origin_m + s * direction);
    if (!grid.Inside(c)) break;
    for (int y = c.y() - 1; y <= c.y() + 1; ++y) {
      for (int x = c.x() - 1; x <= c.x() + 1; ++x) {
        if (!grid.Inside({x, y})) continue;
        for (int i : grid.points_in_cell[static_cast<size_t>(y * grid.width() + x)]) {
          const Eigen::Vector2d d = grid.obstacle_points[static_cast<size_t>(i)].xy_m - origin_m;
          const double along = d.dot(direction);
          if (along < 0 || along >= max_m) continue;
          if (std::abs(d.x() * direction.y() - d.y() * direction.x()) > tolerance) continue;
          met.emplace_back(along, i);
          first_m = std::min(first_m, along);
        }
      }
    }
  }
  std::sort(met.begin(), met.end());
  met.erase(std::unique(met.begin(), met.end()), met.end());  // cells are visited more than once
  RayHit hit{max_m, -1};
  if (!met.empty()) {
    const auto band_end = std::partition_point(
        met.begin(), met.end(), [&](const auto& m) { return m.first <= first_m + kSurfaceDepthM; });
    const auto in_band = static_cast<size_t>(band_end - met.begin());
    const bool surface = in_band >= kSurfacePoints;
    const auto& [along, i] = met[surface ? in_band / 2 : 0];
    hit = {along, grid.obstacle_points[static_cast<size_t>(i)].object};
  }
  for (const ObjectVolume& object : grid.measured_by_footprint) {
    // At the box's mid-height: a footprint test.
    const double t = object.box.RayEntry({origin_m.x(), origin_m.y(), object.box.centre_m.z()},
                                         {direction.x(), direction.y(), 0}, max_m);
    if (t < hit.distance_m) hit = {t, object.id};
  }
  return hit;
}

}  // namespace amaius
