// Objects and passages of a map file: the simulator's ground truth (objects.json, schema
// amaius.objects/1) or an estimated map (report.json, amaius.report/1). Both share the fields
// read here: objects with class, centre_m, size_m, yaw_rad; passages with from_m, to_m and
// clear_width_m.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace amaius {

struct MapObject {
  std::string class_name;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // along its own x, y (yawed) and z
  double yaw_rad = 0;
};

struct MapPassage {
  std::string name;
  Eigen::Vector2d from_m = Eigen::Vector2d::Zero(), to_m = Eigen::Vector2d::Zero();
  double clear_width_m = 0;
};

struct MapFile {
  std::vector<MapObject> objects;
  std::vector<MapPassage> passages;
};

// Throws std::runtime_error naming the file and the entry that is malformed.
MapFile ReadMapFile(const std::filesystem::path& path);

}  // namespace amaius
