#include "core/camera_profile.h"

#include <vector>

#include "core/config_reader.h"

namespace amaius {

std::filesystem::path ResolveCameraProfilePath(const std::string& profile,
                                               const std::filesystem::path& config_dir) {
  std::filesystem::path as_path(profile);
  if (as_path.extension() == ".yaml" || std::filesystem::is_regular_file(as_path)) return as_path;
  return config_dir / "cameras" / (profile + ".yaml");
}

CameraProfile LoadCameraProfile(const std::filesystem::path& file) {
  CameraProfile camera;
  std::vector<double> distortion(camera.distortion.begin(), camera.distortion.end());
  std::vector<double> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::vector<double> translation_m{0, 0, 0};

  ConfigReader reader(LoadYamlFile(file), file.string());
  reader.Read("name", camera.name);
  reader.Read("width_px", camera.width_px, 16, 8192);
  reader.Read("height_px", camera.height_px, 16, 8192);
  reader.Read("fx", camera.fx, 1.0, 1e5);
  reader.Read("fy", camera.fy, 1.0, 1e5);
  reader.Read("cx", camera.cx, 0.0, 8192.0);
  reader.Read("cy", camera.cy, 0.0, 8192.0);
  reader.Read("distortion", distortion, 5);
  reader.Section("body_from_cam", [&](ConfigReader& r) {
    r.Read("rotation", rotation, 9);
    r.Read("translation_m", translation_m, 3);
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        rotation.data());
    if (!(R * R.transpose()).isIdentity(1e-6) || R.determinant() < 0) {
      r.Fail("rotation", "a row-major rotation matrix (orthonormal, determinant +1)");
    }
  });
  if (camera.width_px == 0) reader.Fail("width_px", "the image width in pixels");
  if (camera.height_px == 0) reader.Fail("height_px", "the image height in pixels");
  if (camera.fx == 0 || camera.fy == 0) reader.Fail("fx", "focal lengths fx and fy in pixels");
  reader.Finish();

  std::copy(distortion.begin(), distortion.end(), camera.distortion.begin());
  camera.body_from_cam.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
  camera.body_from_cam.translation() = Eigen::Vector3d(translation_m.data());
  return camera;
}

}  // namespace amaius
