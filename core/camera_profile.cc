#include "core/camera_profile.h"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "core/config_reader.h"

namespace amaius {

std::filesystem::path ResolveCameraProfilePath(const std::string& profile,
                                               const std::filesystem::path& config_dir) {
  std::filesystem::path as_path(profile);
  if (as_path.extension() == ".yaml" || std::filesystem::is_regular_file(as_path)) return as_path;
  return config_dir / "cameras" / (profile + ".yaml");
}

namespace {

CameraProfile BindCameraProfile(const YAML::Node& node, const std::string& source) {
  CameraProfile camera;
  std::vector<double> distortion(camera.distortion.begin(), camera.distortion.end());
  std::vector<double> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::vector<double> translation_m{0, 0, 0};

  ConfigReader reader(node, source);
  reader.Read("name", camera.name);
  reader.Read("width_px", camera.width_px, 16, 8192);
  reader.Read("height_px", camera.height_px, 16, 8192);
  reader.Read("fx", camera.fx, 1.0, 1e5);
  reader.Read("fy", camera.fy, 1.0, 1e5);
  reader.Read("cx", camera.cx, 0.0, 8192.0);
  reader.Read("cy", camera.cy, 0.0, 8192.0);
  reader.Read("distortion", distortion, 5);
  std::vector<double> detector_input_px{0, 0};
  reader.Read("detector_input_px", detector_input_px, 2);
  reader.Section("body_from_cam", [&](ConfigReader& r) {
    r.Read("rotation", rotation, 9);
    r.Read("translation_m", translation_m, 3);
    const Eigen::Matrix3d R =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
    if (!(R * R.transpose()).isIdentity(1e-6) || R.determinant() < 0) {
      r.Fail("rotation", "a row-major rotation matrix (orthonormal, determinant +1)");
    }
  });
  if (camera.width_px == 0) reader.Fail("width_px", "the image width in pixels");
  if (camera.height_px == 0) reader.Fail("height_px", "the image height in pixels");
  if (camera.fx == 0 || camera.fy == 0) reader.Fail("fx", "focal lengths fx and fy in pixels");
  const auto input_side = [](double px) { return px >= 0 && px <= 4096 && std::fmod(px, 32) == 0; };
  if (!input_side(detector_input_px[0]) || !input_side(detector_input_px[1]) ||
      (detector_input_px[0] == 0) != (detector_input_px[1] == 0)) {
    reader.Fail("detector_input_px", "[width, height] in pixels, multiples of 32 up to 4096");
  }
  camera.detector_input_width_px = static_cast<int>(detector_input_px[0]);
  camera.detector_input_height_px = static_cast<int>(detector_input_px[1]);
  reader.Finish();

  std::copy(distortion.begin(), distortion.end(), camera.distortion.begin());
  camera.body_from_cam.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
  camera.body_from_cam.translation() = Eigen::Vector3d(translation_m.data());
  return camera;
}

}  // namespace

CameraProfile LoadCameraProfile(const std::filesystem::path& file) {
  return BindCameraProfile(LoadYamlFile(file), file.string());
}

CameraProfile ParseCameraProfile(const std::string& text, const std::string& source) {
  return BindCameraProfile(ParseYaml(text, source), source);
}

CameraProfile LoadCameraFile(const std::filesystem::path& file) {
  if (file.extension() == ".yaml" || file.extension() == ".yml") return LoadCameraProfile(file);
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot read the camera file");
  std::map<std::string, double> values;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string key, value;
    static const std::set<std::string> known{"width", "height", "fx", "fy", "cx", "cy",
                                             "k1",    "k2",     "p1", "p2", "k3"};
    while (words >> key) {
      if (!known.count(key)) continue;  // other words (fps, notes) are not the camera's
      const std::string where = file.string() + ":" + std::to_string(line_number) + ": " + key;
      if (!(words >> value)) throw ConfigError(where + ": expected a value");
      try {
        values[key] = std::stod(value);
      } catch (const std::logic_error&) {
        throw ConfigError(where + ": expected a number, got '" + value + "'");
      }
    }
  }
  CameraProfile camera;
  camera.name = file.stem().string();
  auto required = [&](const char* key) {
    auto it = values.find(key);
    if (it == values.end() || !(it->second > 0))
      throw ConfigError(file.string() + ": " + key + ": expected a positive number");
    return it->second;
  };
  camera.width_px = static_cast<int>(required("width"));
  camera.height_px = static_cast<int>(required("height"));
  camera.fx = required("fx");
  camera.fy = required("fy");
  camera.cx = required("cx");
  camera.cy = required("cy");
  const char* distortion_keys[] = {"k1", "k2", "p1", "p2", "k3"};
  for (size_t i = 0; i < 5; ++i)
    if (auto it = values.find(distortion_keys[i]); it != values.end())
      camera.distortion[i] = it->second;
  return camera;
}

}  // namespace amaius
