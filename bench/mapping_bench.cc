// Mapping speed: refinement of 1 000, 10 000 and 100 000 raw volumes in both modes (target:
// 100 000 in under 1 s in amaius mode), volume building for a frame with 20 detections and
// 2 000 visible points (target under 2 ms), and finding the walls' turn in a 100 000-point map
// (each map the survey reports does it once).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "bench/bench_util.h"
#include "core/settings.h"
#include "mapping/object_map.h"
#include "mapping/refinement.h"
#include "mapping/room_axes.h"
#include "mapping/volume_builder.h"

namespace amaius {
namespace {

using bench::Since;

// Volumes as a flight gives them: objects on a floor, each seen many times with jitter.
std::vector<ObjectVolume> RawVolumes(size_t count, std::mt19937& rng) {
  const size_t objects = std::max<size_t>(1, count / 200);
  std::uniform_real_distribution<double> where(0, std::sqrt(static_cast<double>(objects)) * 2.0);
  std::normal_distribution<double> jitter(0, 0.05);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> truth;
  for (size_t i = 0; i < objects; ++i)
    truth.push_back({{where(rng), where(rng), 0.45}, {0.5, 0.5, 0.9}});
  std::vector<ObjectVolume> volumes;
  for (size_t i = 0; i < count; ++i) {
    const auto& [centre, size] = truth[i % objects];
    ObjectVolume v;
    v.class_name = "chair";
    v.confidence = 0.8;
    v.box.centre_m = centre + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
    v.box.size_m = size * (1 + jitter(rng));
    v.box.yaw_rad = jitter(rng);
    v.frame_index = static_cast<int64_t>(i / objects);
    for (uint64_t p = 0; p < 20; ++p) v.point_ids.push_back((i % objects) * 1000 + p);
    volumes.push_back(std::move(v));
  }
  return volumes;
}

void RefinementSpeed(const MappingSettings& settings) {
  std::mt19937 rng(1);
  const CameraProfile camera{
      "bench", 960, 720, 920, 920, 480, 360, {}, Eigen::Isometry3d::Identity()};
  for (size_t count : {1000, 10000, 100000}) {
    const auto volumes = RawVolumes(count, rng);
    auto start = std::chrono::steady_clock::now();
    const auto paper = RefinePaper(volumes, settings);
    const double paper_s = Since(start);
    start = std::chrono::steady_clock::now();
    ObjectMap map(camera, settings);
    for (const ObjectVolume& v : volumes) map.Add(v);
    const auto amaius = map.Objects({});
    const double amaius_s = Since(start);
    std::printf(
        "mapping_refinement volumes=%zu paper_s=%.4f paper_objects=%lld amaius_s=%.4f "
        "amaius_objects=%lld "
        "(target amaius 100000 < 1 s)\n",
        count, paper_s, static_cast<long long>(paper.stages.reported), amaius_s,
        static_cast<long long>(amaius.stages.reported));
  }
}

void VolumeBuildingSpeed(const MappingSettings& settings) {
  const CameraProfile camera{
      "tello", 960, 720, 920, 920, 480, 360, {-0.01, 0.02, 0, 0, 0}, Eigen::Isometry3d::Identity()};
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 960), v(0, 720), depth(1, 5), share(0, 1);
  MapObservation observation;
  std::vector<double> object_depth_m;
  for (int i = 0; i < 20; ++i) {
    Detection d;
    d.class_name = "chair";
    d.confidence = 0.7f;
    d.box_px = cv::Rect2f(static_cast<float>(i % 5 * 192 + 36),
                          static_cast<float>(i / 5 * 180 + 10), 120, 160);  // a 5 by 4 grid
    observation.detections.push_back(d);
    object_depth_m.push_back(depth(rng));
  }
  // 60 points on each object (its front 0.3 m deep), the rest on a wall behind them.
  for (uint64_t i = 0; i < 2000; ++i) {
    double z = 6 + share(rng), px = u(rng), py = v(rng);
    if (i < 1200) {
      const cv::Rect2f& box = observation.detections[i % 20].box_px;
      px = box.x + share(rng) * box.width;
      py = box.y + share(rng) * box.height;
      z = object_depth_m[i % 20] + 0.3 * share(rng);
    }
    observation.points.push_back({i, {(px - 480) * z / 920, (py - 360) * z / 920, z}, {px, py}});
  }
  VolumeBuilder builder(camera, settings);
  std::vector<double> seconds;
  std::vector<ObjectVolume> volumes;
  for (int frame = 0; frame < 2000; ++frame) {
    volumes.clear();
    observation.frame_index = frame;
    const auto start = std::chrono::steady_clock::now();
    builder.Build(observation, volumes);
    seconds.push_back(Since(start));
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf(
      "mapping_volume_building detections=20 points=2000 median_ms=%.3f p95_ms=%.3f "
      "volumes_per_frame=%zu "
      "(target < 2 ms)\n",
      seconds[seconds.size() / 2] * 1e3, seconds[seconds.size() * 95 / 100] * 1e3, volumes.size());
}

void RoomYawSpeed() {
  // A 10 m by 8 m room turned by 20 deg: 60 000 points on its walls (1 cm off them), 40 000 on
  // the furniture and clutter inside.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> share(0, 1);
  std::normal_distribution<double> off(0, 0.01);
  const double c = std::cos(20 * M_PI / 180), s = std::sin(20 * M_PI / 180);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100000; ++i) {
    double x = 10 * share(rng), y = 8 * share(rng);
    if (i < 60000) {
      const int wall = i % 4;
      if (wall < 2)
        x = wall * 10 + off(rng);
      else
        y = (wall - 2) * 8 + off(rng);
    }
    points.emplace_back(c * x - s * y, s * x + c * y, 0.1 + 1.8 * share(rng));
  }
  std::vector<double> seconds;
  double yaw_deg = 0;
  for (int run = 0; run < 5; ++run) {
    const auto start = std::chrono::steady_clock::now();
    yaw_deg = RoomYaw(points).value_or(NAN) * 180 / M_PI;
    seconds.push_back(Since(start));
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("mapping_room_yaw points=100000 median_ms=%.1f yaw_deg=%.1f (walls at 20.0)\n",
              seconds[seconds.size() / 2] * 1e3, yaw_deg);
}

}  // namespace
}  // namespace amaius

int main() {
  const amaius::MappingSettings settings;
  amaius::RefinementSpeed(settings);
  amaius::VolumeBuildingSpeed(settings);
  amaius::RoomYawSpeed();
  return 0;
}
