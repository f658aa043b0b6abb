#include "sim/scene.h"

#include <cmath>
#include <cstdlib>

#include "core/config_reader.h"

namespace amaius {
namespace {

void BindLook(ConfigReader& reader, SurfaceLook& look) {
  reader.Read("texture", look.texture);
  reader.Read("tile_m", look.tile_m, 0.01, 100.0);
  reader.Read("shade", look.shade, 0.0, 4.0);
}

void ReadPoint(ConfigReader& reader, const char* key, Eigen::Vector2d& point) {
  std::vector<double> xy{point.x(), point.y()};
  reader.Read(key, xy, 2);
  point = {xy[0], xy[1]};
}

}  // namespace

std::filesystem::path DataDir() {
  const char* env = std::getenv("AMAIUS_DATA");
  return env != nullptr && *env != '\0' ? std::filesystem::path(env)
                                        : std::filesystem::path(AMAIUS_DATA_DIR);
}

Scene LoadScene(const std::filesystem::path& path) {
  Scene scene;
  scene.source = path;
  ConfigReader reader(LoadYamlFile(path), path.string());
  reader.Read("name", scene.name);
  reader.Read("floor_m", scene.floor_m, 3);
  reader.Section("floor", [&](ConfigReader& r) { BindLook(r, scene.floor_look); });
  reader.Read("ceiling_height_m", scene.ceiling_height_m, 1.5, 20.0);
  reader.Section("ceiling", [&](ConfigReader& r) { BindLook(r, scene.ceiling_look); });
  reader.List("walls", [&](ConfigReader& r, size_t) {
    Wall& wall = scene.walls.emplace_back();
    wall.height_m = scene.ceiling_height_m;
    r.Read("polyline_m", wall.polyline_m, 2);
    r.Read("height_m", wall.height_m, 0.05, 20.0);
    BindLook(r, wall.look);
  });
  reader.List("posters", [&](ConfigReader& r, size_t) {
    Poster& poster = scene.posters.emplace_back();
    r.Read("image", poster.image);
    ReadPoint(r, "from_m", poster.from_m);
    ReadPoint(r, "to_m", poster.to_m);
    r.Read("bottom_m", poster.bottom_m, 0.0, 20.0);
    r.Read("height_m", poster.height_m, 0.05, 20.0);
  });
  reader.List("objects", [&](ConfigReader& r, size_t) {
    SceneObject& object = scene.objects.emplace_back();
    // Obstacles need not be COCO classes (a waste bin is not): they block passages all the same.
    r.Read("class", object.class_name);
    if (object.class_name.empty()) r.Fail("class", "the object's class");
    ReadPoint(r, "position_m", object.position_m);
    double yaw_deg = 0;
    r.Read("yaw_deg", yaw_deg, -360.0, 360.0);
    object.yaw_rad = yaw_deg * M_PI / 180.0;
    std::vector<double> size{object.size_m.x(), object.size_m.y(), object.size_m.z()};
    r.Read("size_m", size, 3);
    object.size_m = {size[0], size[1], size[2]};
    if (object.size_m.minCoeff() <= 0) r.Fail("size_m", "three positive sizes");
    r.Read("bottom_m", object.bottom_m, 0.0, 20.0);
    r.Read("photo", object.photo);
    r.Read("photo_of", object.photo_of);
  });
  reader.List("passages", [&](ConfigReader& r, size_t) {
    Passage& passage = scene.passages.emplace_back();
    r.Read("name", passage.name);
    ReadPoint(r, "from_m", passage.from_m);
    ReadPoint(r, "to_m", passage.to_m);
  });
  reader.Section("light", [&](ConfigReader& r) {
    r.Read("ambient", scene.light.ambient, 0.0, 2.0);
    r.Read("directional", scene.light.directional, 0.0, 2.0);
    std::vector<double> direction{scene.light.direction.x(), scene.light.direction.y(),
                                  scene.light.direction.z()};
    r.Read("direction", direction, 3);
    scene.light.direction = Eigen::Vector3d(direction[0], direction[1], direction[2]);
    if (scene.light.direction.norm() < 1e-9) r.Fail("direction", "a non-zero vector");
  });
  reader.List("flight", [&](ConfigReader& r, size_t) {
    Waypoint& waypoint = scene.flight.emplace_back();
    std::vector<double> position{0, 0, 1};
    r.Read("position_m", position, 3);
    waypoint.position_m = {position[0], position[1], position[2]};
    double yaw_deg = 0;
    r.Read("yaw_deg", yaw_deg, -720.0, 720.0);
    waypoint.yaw_rad = yaw_deg * M_PI / 180.0;
    r.Read("speed_m_s", waypoint.speed_m_s, 0.05, 5.0);
    r.Read("hover_s", waypoint.hover_s, 0.0, 600.0);
  });
  reader.Section("wobble", [&](ConfigReader& r) {
    r.Read("position_m", scene.wobble.position_m, 0.0, 1.0);
    r.Read("yaw_rad", scene.wobble.yaw_rad, 0.0, 1.0);
    r.Read("tilt_rad", scene.wobble.tilt_rad, 0.0, 1.0);
  });
  if (scene.floor_m.empty()) reader.Fail("floor_m", "the floor polygon");
  if (scene.flight.empty()) reader.Fail("flight", "a list of waypoints");
  reader.Finish();
  scene.light.direction.normalize();
  return scene;
}

std::filesystem::path ResolveSceneImage(const Scene& scene, const std::string& image) {
  const std::filesystem::path path(image);
  if (path.is_absolute()) return path;
  const std::filesystem::path beside = scene.source.parent_path() / path;
  if (std::filesystem::exists(beside)) return beside;
  return DataDir() / "textures" / path;
}

}  // namespace amaius
