// The accessibility analysis of a map: passages with their clear width and a verdict per
// mobility profile, the objects that narrow each one and the width gained by moving each,
// 1525 mm turning spaces, and protruding-object hazards (ACCESSIBILITY.md has the figures).
//
// Passages come two ways: routes the surveyor names (a walking line each, e.g. from config or
// from a simulator folder's objects.json), measured like the ground truth; and discovered ones,
// the stretches of the free space's medial axis where it is narrower than
// passage_max_width_m, by its clearance and measured across, less its spurs into corners.
// Widths are measured perpendicular to the walking line every 2 cm as the
// sum of the reaches to the first obstacle on either side.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/settings.h"
#include "mapping/occupancy_grid.h"
#include "mapping/verdict.h"

namespace amaius {

struct Route {
  std::string name;
  Eigen::Vector2d from_m = Eigen::Vector2d::Zero(), to_m = Eigen::Vector2d::Zero();
};

struct PassageReport {
  std::string name;
  bool declared = false;  // a named route; else discovered
  Eigen::Vector2d from_m = Eigen::Vector2d::Zero(), to_m = Eigen::Vector2d::Zero();
  double length_m = 0;
  double clear_width_m = 0;
  Eigen::Vector2d narrowest_m = Eigen::Vector2d::Zero();
  std::vector<double> widths_m;  // every 2 cm from from_m to to_m
  struct ProfileVerdict {
    std::string profile;
    Verdict verdict = Verdict::kFail;
    double narrow_length_m = 0;  // longest stretch narrower than the profile's pass width
  };
  std::vector<ProfileVerdict> verdicts;
  struct Limiter {
    int object = -1;
    double width_gained_m = 0;  // if it were moved away
  };
  std::vector<Limiter> limiters;
};

struct TurningSpace {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double clear_diameter_m = 0;
};

struct Hazard {
  int object = -1;
  double underside_m = 0;   // above the floor
  double protrusion_m = 0;  // beyond the structure below it
};

struct AccessibilityMap {
  FloorPlane floor;
  OccupancyGrid grid;
  std::vector<PassageReport> passages;
  std::vector<TurningSpace> turning_spaces;
  std::vector<Hazard> hazards;
};

AccessibilityMap AnalyseAccessibility(const GridInput& input, const std::vector<Route>& routes,
                                      const MappingSettings& settings);

// The verdict of a width profile (samples spacing_m apart) for one mobility profile.
PassageReport::ProfileVerdict Judge(const std::vector<double>& widths_m, double spacing_m,
                                    const MobilityProfile& profile);

}  // namespace amaius
