// A camera profile: image size, pinhole intrinsics, plumb-bob distortion and where the camera
// sits on the drone (body frame U: x forward, y left, z up; camera frame C: OpenCV, z forward).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace amaius {

struct CameraProfile {
  std::string name;
  int width_px = 0;
  int height_px = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;      // pixels
  std::array<double, 5> distortion{};          // k1, k2, p1, p2, k3 (OpenCV order)
  Eigen::Isometry3d body_from_cam = Eigen::Isometry3d::Identity();
  // The detector's network input that suits this camera's frames (multiples of 32); 0 x 0: the
  // model's own. The detector settings' input size, when set, goes before it.
  int detector_input_width_px = 0, detector_input_height_px = 0;

  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  cv::Mat DistortionCoefficients() const { return cv::Mat(distortion, true).reshape(1, 1); }
};

// A profile argument is a path when it names an existing file or ends in .yaml; otherwise it is
// a name looked up as <config_dir>/cameras/<name>.yaml.
std::filesystem::path ResolveCameraProfilePath(const std::string& profile,
                                               const std::filesystem::path& config_dir);

// Loads and validates a profile file. Throws ConfigError.
CameraProfile LoadCameraProfile(const std::filesystem::path& file);
// The same from a profile's YAML text; source names it in messages.
CameraProfile ParseCameraProfile(const std::string& text, const std::string& source);

// A profile file (.yaml) or plain intrinsics text: "key value" pairs for width, height, fx,
// fy, cx, cy and optionally k1 k2 p1 p2 k3, any number per line, '#' comments (the form
// datasets ship, e.g. KITTI's intrinsics.txt). Throws ConfigError naming what is missing.
CameraProfile LoadCameraFile(const std::filesystem::path& file);

}  // namespace amaius
