#include "core/tum_trajectory.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace amaius {

Trajectory ReadTumTrajectory(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read trajectory " + path.string());
  Trajectory trajectory;
  std::string line;
  for (int number = 1; std::getline(file, line); ++number) {
    const size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    std::istringstream row(line);
    double values[8];
    for (double& value : values) row >> value;
    const Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);
    if (!row || !std::isfinite(values[0]) || std::abs(q.norm() - 1.0) > 1e-2) {
      throw std::runtime_error(fmt::format("{}:{}: expected 't tx ty tz qx qy qz qw' with a unit "
                                           "quaternion, got '{}'", path.string(), number, line));
    }
    StampedPose pose;
    pose.t_s = values[0];
    pose.world_from_cam.linear() = q.normalized().toRotationMatrix();
    pose.world_from_cam.translation() = Eigen::Vector3d(values[1], values[2], values[3]);
    trajectory.push_back(pose);
  }
  return trajectory;
}

void WriteTumTrajectory(const Trajectory& trajectory, const std::filesystem::path& path) {
  std::ofstream file(path);
  file << "# t tx ty tz qx qy qz qw (world_from_cam, metres)\n";
  for (const StampedPose& pose : trajectory) {
    const Eigen::Quaterniond q(pose.world_from_cam.linear());
    const Eigen::Vector3d& p = pose.world_from_cam.translation();
    file << fmt::format("{:.6f} {:.6f} {:.6f} {:.6f} {:.9f} {:.9f} {:.9f} {:.9f}\n", pose.t_s,
                        p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  }
  file.flush();
  if (!file) throw std::runtime_error("writing " + path.string() + " failed (disk full?)");
}

}  // namespace amaius
