#include "sim/map_file.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace amaius {
namespace {

template <int N>
Eigen::Matrix<double, N, 1> Vector(const YAML::Node& node) {
  if (!node.IsSequence() || node.size() != N) throw std::invalid_argument("expected " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = node[static_cast<size_t>(i)].as<double>();
  return v;
}

}  // namespace

MapFile ReadMapFile(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());  // JSON is YAML
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
  MapFile map;
  const auto entry = [&](const char* list, size_t i, const auto& read) {
    try {
      read(root[list][i]);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{}: {}[{}]: {}", path.string(), list, i, e.what()));
    }
  };
  if (root["objects"]) {
    for (size_t i = 0; i < root["objects"].size(); ++i) {
      entry("objects", i, [&](const YAML::Node& node) {
        MapObject object;
        object.class_name = node["class"].as<std::string>();
        object.centre_m = Vector<3>(node["centre_m"]);
        object.size_m = Vector<3>(node["size_m"]);
        object.yaw_rad = node["yaw_rad"] ? node["yaw_rad"].as<double>() : 0.0;
        map.objects.push_back(object);
      });
    }
  }
  if (root["passages"]) {
    for (size_t i = 0; i < root["passages"].size(); ++i) {
      entry("passages", i, [&](const YAML::Node& node) {
        MapPassage passage;
        passage.name = node["name"] ? node["name"].as<std::string>() : "";
        passage.from_m = Vector<2>(node["from_m"]);
        passage.to_m = Vector<2>(node["to_m"]);
        passage.clear_width_m = node["clear_width_m"].as<double>();
        map.passages.push_back(passage);
      });
    }
  }
  return map;
}

}  // namespace amaius
