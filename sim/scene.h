// A survey scene: floor and walls as polygons with heights, posters, furniture with class,
// position, yaw and size, passages whose clear width the map must measure, and light.
// Loaded from YAML (sim/scenes/*.yaml); all lengths in metres, the world z up.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/flight.h"

namespace amaius {

struct SurfaceLook {
  std::string texture;  // image path: absolute, beside the scene, or under the data textures/
  double tile_m = 1.0;  // the texture repeats every tile_m metres
  double shade = 1.0;   // brightness factor
};

struct Wall {
  std::vector<Eigen::Vector2d> polyline_m;  // a chain of segments
  double height_m = 2.5;
  SurfaceLook look;
};

// A picture on a wall: a vertical rectangle standing on the segment from -> to.
struct Poster {
  std::string image;
  Eigen::Vector2d from_m{0, 0}, to_m{1, 0};
  double bottom_m = 1.0;
  double height_m = 0.8;
};

struct SceneObject {
  std::string class_name;  // COCO class where there is one
  Eigen::Vector2d position_m{0, 0};  // centre of the footprint
  double yaw_rad = 0;                // rotation of the footprint about z
  Eigen::Vector3d size_m{0.5, 0.5, 0.9};  // width (along its x), depth (along its y), height
  double bottom_m = 0;                    // height of its underside (wall shelves, signs)
  std::string photo;                      // explicit picture for its faces
  std::string photo_of;  // else a detection photo's file name: its largest box of the class
                         // textures the faces; both empty pick one of the class's photos
};

struct Passage {
  std::string name;
  Eigen::Vector2d from_m{0, 0}, to_m{1, 0};  // the walking line along the passage
};

struct Light {
  double ambient = 0.65;
  Eigen::Vector3d direction{0.3, 0.2, -1.0};  // of the light's travel
  double directional = 0.35;
};

struct Scene {
  std::string name;
  std::filesystem::path source;  // the YAML file
  std::vector<Eigen::Vector2d> floor_m;  // floor polygon (counter-clockwise or clockwise)
  SurfaceLook floor_look;
  double ceiling_height_m = 2.6;
  SurfaceLook ceiling_look;
  std::vector<Wall> walls;
  std::vector<Poster> posters;
  std::vector<SceneObject> objects;
  std::vector<Passage> passages;
  Light light;
  std::vector<Waypoint> flight;  // the survey flight through the scene
  Wobble wobble;
};

// Throws ConfigError naming the file, line and key of what is wrong.
Scene LoadScene(const std::filesystem::path& path);

// Resolves an image path named by a scene: absolute, beside the scene, then under
// $AMAIUS_DATA/textures (default ../shared/data/textures).
std::filesystem::path ResolveSceneImage(const Scene& scene, const std::string& image);

// The shared data folder: $AMAIUS_DATA, else the build's default.
std::filesystem::path DataDir();

}  // namespace amaius
