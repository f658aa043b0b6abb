#include "mapping/accessibility.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mapping/skeleton.h"

namespace amaius {
namespace {

constexpr double kSampleM = 0.02;
constexpr double kMaxReachM = 10.0;
constexpr double kMinGapM = 0.3;  // narrower gaps on the medial axis are clutter, not passages
// A branch of the medial axis widening this fast (metres of clearance per metre) from its tip
// leads into a corner: no passage (where two walls meet at 135 deg it widens 0.38).
constexpr double kSpurWideningSlope = 0.3;

Eigen::Vector2d Left(const Eigen::Vector2d& along) { return {-along.y(), along.x()}; }

struct Profile {
  std::vector<double> widths_m;
  std::vector<Eigen::Vector2d> at_m;
  std::vector<std::array<int, 2>> by;  // the objects hit on either side
};

// Widths across the walking line at each sample point.
Profile MeasureAcross(const OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& samples,
                      const Eigen::Vector2d& along) {
  Profile profile;
  const Eigen::Vector2d left = Left(along);
  for (const Eigen::Vector2d& p : samples) {
    const RayHit a = CastRay(grid, p, left, kMaxReachM);
    const RayHit b = CastRay(grid, p, -left, kMaxReachM);
    profile.widths_m.push_back(a.distance_m + b.distance_m);
    profile.at_m.push_back(p);
    profile.by.push_back({a.object, b.object});
  }
  return profile;
}

std::vector<Eigen::Vector2d> SampleLine(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const double length = (to - from).norm();
  const int steps = std::max(1, static_cast<int>(std::round(length / kSampleM)));
  std::vector<Eigen::Vector2d> samples;
  for (int i = 0; i <= steps; ++i)
    samples.push_back(from + (to - from) * (static_cast<double>(i) / steps));
  return samples;
}

void Finish(PassageReport& passage, const Profile& profile,
            const std::vector<Eigen::Vector2d>& samples, const Eigen::Vector2d& along,
            const AccessibilityMap& map, const MappingSettings& settings) {
  passage.widths_m = profile.widths_m;
  const auto narrowest = std::min_element(profile.widths_m.begin(), profile.widths_m.end());
  const auto k = static_cast<size_t>(narrowest - profile.widths_m.begin());
  passage.clear_width_m = *narrowest;
  passage.narrowest_m = profile.at_m[k];
  for (const MobilityProfile& mobility : settings.profiles) {
    passage.verdicts.push_back(Judge(
        profile.widths_m, passage.length_m / std::max<size_t>(1, samples.size() - 1), mobility));
  }
  for (int object : profile.by[k]) {
    if (object < 0) continue;
    const bool seen = std::any_of(passage.limiters.begin(), passage.limiters.end(),
                                  [&](const auto& l) { return l.object == object; });
    if (seen) continue;
    const Profile moved = MeasureAcross(WithoutObject(map.grid, object), samples, along);
    const double width = *std::min_element(moved.widths_m.begin(), moved.widths_m.end());
    passage.limiters.push_back({object, width - passage.clear_width_m});
  }
}

void DiscoverPassages(AccessibilityMap& map, const MappingSettings& settings) {
  const OccupancyGrid& grid = map.grid;
  cv::Mat1b free = grid.state == kFree;
  cv::morphologyEx(free, free, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  free.setTo(0, grid.state == kOccupied);
  cv::Mat1b axis = Skeleton(free);
  // The axis's own clearance, to the edge of the free space (an obstacle, or what no camera saw
  // across): where it is narrower than a gap it is clutter or a fringe of rays beyond a wall;
  // the spurs left running into corners are no passages either.
  cv::Mat free_distance;
  cv::distanceTransform(free, free_distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const cv::Mat1f free_clearance_m = free_distance * grid.cell_m;
  axis.setTo(0, free_clearance_m * 2 < kMinGapM);
  PruneSpurs(axis, free_clearance_m, grid.cell_m, kSpurWideningSlope);
  axis.setTo(0, grid.clearance_m * 2 >= settings.passage_max_width_m);
  axis.setTo(0, grid.clearance_m * 2 < kMinGapM);
  cv::Mat1i labels;
  const int count = cv::connectedComponents(axis, labels, 8, CV_32S);
  std::vector<std::vector<Eigen::Vector2d>> cells(static_cast<size_t>(count));
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) {
      if (labels(y, x) > 0) cells[static_cast<size_t>(labels(y, x))].push_back(grid.CentreOf(x, y));
    }
  }
  int discovered = 0;
  for (size_t c = 1; c < cells.size(); ++c) {
    const auto& points = cells[c];
    if (points.size() < 2) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::Vector2d along =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(1);
    double lo = 1e300, hi = -1e300;
    for (const auto& p : points) {
      lo = std::min(lo, (p - mean).dot(along));
      hi = std::max(hi, (p - mean).dot(along));
    }
    if (hi - lo < settings.passage_min_length_m) continue;
    std::vector<Eigen::Vector2d> samples = points;
    std::sort(samples.begin(), samples.end(), [&](const auto& a, const auto& b) {
      return (a - mean).dot(along) < (b - mean).dot(along);
    });
    PassageReport passage;
    passage.from_m = mean + lo * along;
    passage.to_m = mean + hi * along;
    passage.length_m = hi - lo;
    Finish(passage, MeasureAcross(grid, samples, along), samples, along, map, settings);
    // Narrow by its clearance but not across (the rays run out past a fringe of free cells
    // beyond a wall): not a passage.
    if (passage.clear_width_m >= settings.passage_max_width_m) continue;
    passage.name = "passage " + std::to_string(++discovered);
    map.passages.push_back(std::move(passage));
  }
}

void FindTurningSpaces(AccessibilityMap& map, const MappingSettings& settings) {
  const OccupancyGrid& grid = map.grid;
  cv::Mat distance;
  cv::distanceTransform(grid.state == kFree, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::Mat1f clear = distance * grid.cell_m;
  const double radius = settings.turning_diameter_m / 2;
  while (true) {
    double best = 0;
    cv::Point at;
    cv::minMaxLoc(clear, nullptr, &best, nullptr, &at);
    if (best < radius) break;
    map.turning_spaces.push_back({grid.CentreOf(at.x, at.y), 2 * best});
    cv::circle(clear, at, static_cast<int>(std::ceil(settings.turning_diameter_m / grid.cell_m)),
               0.0f, cv::FILLED);
  }
}

void FindHazards(AccessibilityMap& map, const GridInput& input, const MappingSettings& settings) {
  const OccupancyGrid& grid = map.grid;
  cv::Mat1b low(grid.state.size(), 255);  // 0 where something stands below the protrusion height
  for (const Eigen::Vector3d& p : input.points_world) {
    const double above = p.z() - map.floor.HeightAt(p.head<2>());
    if (above < settings.floor_clearance_m || above > settings.protrusion_min_height_m) continue;
    const Eigen::Vector2i c = grid.CellOf(p.head<2>());
    if (grid.Inside(c)) low(c.y(), c.x()) = 0;
  }
  cv::Mat distance;
  cv::distanceTransform(low, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  for (const ObjectVolume& object : grid.objects) {
    const double underside =
        object.box.Bottom() - map.floor.HeightAt(object.box.centre_m.head<2>());
    if (underside < settings.protrusion_min_height_m) continue;
    double protrusion = 0;
    for (const Eigen::Vector2d& corner : object.box.FootprintCorners()) {
      const Eigen::Vector2i c = grid.CellOf(corner);
      if (grid.Inside(c))
        protrusion = std::max(protrusion, distance.at<float>(c.y(), c.x()) * grid.cell_m);
    }
    if (protrusion > settings.protrusion_limit_m)
      map.hazards.push_back({object.id, underside, protrusion});
  }
}

}  // namespace

PassageReport::ProfileVerdict Judge(const std::vector<double>& widths_m, double spacing_m,
                                    const MobilityProfile& profile) {
  PassageReport::ProfileVerdict verdict;
  verdict.profile = profile.name;
  double run = 0, narrowest = 1e300;
  for (double w : widths_m) {
    narrowest = std::min(narrowest, w);
    run = w < profile.pass_width_m ? run + spacing_m : 0;
    verdict.narrow_length_m = std::max(verdict.narrow_length_m, run);
  }
  if (narrowest >= profile.pass_width_m) {
    verdict.verdict = Verdict::kPass;
  } else if (narrowest >= profile.pinch_width_m &&
             verdict.narrow_length_m <= profile.pinch_max_length_m) {
    verdict.verdict = Verdict::kPinch;
  } else {
    verdict.verdict = Verdict::kFail;
  }
  return verdict;
}

AccessibilityMap AnalyseAccessibility(const GridInput& input, const std::vector<Route>& routes,
                                      const MappingSettings& settings) {
  AccessibilityMap map;
  map.floor = input.floor;
  map.grid = BuildOccupancyGrid(input, settings);
  for (const Route& route : routes) {
    PassageReport passage;
    passage.name = route.name;
    passage.declared = true;
    passage.from_m = route.from_m;
    passage.to_m = route.to_m;
    passage.length_m = (route.to_m - route.from_m).norm();
    const auto samples = SampleLine(route.from_m, route.to_m);
    const Eigen::Vector2d along = (route.to_m - route.from_m).normalized();
    Finish(passage, MeasureAcross(map.grid, samples, along), samples, along, map, settings);
    map.passages.push_back(std::move(passage));
  }
  DiscoverPassages(map, settings);
  FindTurningSpaces(map, settings);
  FindHazards(map, input, settings);
  return map;
}

}  // namespace amaius
