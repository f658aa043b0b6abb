#include "mapping/volume_builder.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <opencv2/calib3d.hpp>

namespace amaius {
namespace {

// Boxes this close to the image border (share of its size) are taken as cut by it: detectors
// rarely reach the last pixels.
constexpr float kBorderShare = 0.03f;
constexpr double kMinDepthM = 0.05;
constexpr double kSurfaceGapM = 0.15;  // depth gap that ends a surface
constexpr double kRunFactor = 4;

double Percentile(std::vector<double>& values, double fraction) {
  const auto k =
      static_cast<size_t>(std::lround(fraction * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace

double VolumeBuilder::BoundedRear(double front_m, double paper_rear_m) {
  // Nothing seen through the box lies behind the object: a wall it stands against ends it...
  std::sort(depths_.begin(), depths_.end());
  const double farthest_m = depths_.back();
  // ...and a surface running on without a gap from the front (the side of a bench seen end-on)
  // carries it on, up to a few times the paper's depth.
  const auto front = std::lower_bound(depths_.begin(), depths_.end(), front_m);
  double run_m = front_m;
  for (auto it = front; it != depths_.end() && *it - run_m <= kSurfaceGapM; ++it) run_m = *it;
  const double run_limit_m = front_m + kRunFactor * (paper_rear_m - front_m);
  return std::max(
      {front_m + kMinDepthM, std::min(paper_rear_m, farthest_m), std::min(run_m, run_limit_m)});
}

VolumeBuilder::VolumeBuilder(const CameraProfile& camera, const MappingSettings& settings)
    : camera_(camera), settings_(settings) {}

void VolumeBuilder::Build(const MapObservation& observation, std::vector<ObjectVolume>& volumes) {
  stats_.detections += static_cast<int64_t>(observation.detections.size());
  if (observation.detections.empty()) return;
  const Eigen::Isometry3d cam_from_world = observation.world_from_cam.inverse();
  cam_.resize(observation.points.size());
  for (size_t i = 0; i < observation.points.size(); ++i) {
    cam_[i] = cam_from_world * observation.points[i].position_world;
  }
  // Box corners undistorted to the pinhole image, all detections at once.
  std::vector<cv::Point2f> corners_px;
  for (const Detection& d : observation.detections) {
    corners_px.emplace_back(d.box_px.x, d.box_px.y);
    corners_px.emplace_back(d.box_px.x + d.box_px.width, d.box_px.y + d.box_px.height);
  }
  std::vector<cv::Point2f> pinhole_px;
  cv::undistortPoints(corners_px, pinhole_px, camera_.K(), camera_.DistortionCoefficients(),
                      cv::noArray(), camera_.K());

  // The points inside each box, and inside it less its margins.
  const size_t n = observation.detections.size();
  in_box_.resize(n);
  in_margin_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const cv::Rect2f& box = observation.detections[k].box_px;
    const float mx = box.width * static_cast<float>(settings_.box_margin);
    const float my = box.height * static_cast<float>(settings_.box_margin);
    in_box_[k].clear();
    in_margin_[k].clear();
    for (uint32_t i = 0; i < observation.points.size(); ++i) {
      const Eigen::Vector2d& px = observation.points[i].pixel;
      if (cam_[i].z() <= 0 || px.x() < box.x || px.x() > box.x + box.width || px.y() < box.y ||
          px.y() > box.y + box.height) {
        continue;
      }
      in_box_[k].push_back(i);
      if (px.x() >= box.x + mx && px.x() <= box.x + box.width - mx && px.y() >= box.y + my &&
          px.y() <= box.y + box.height - my) {
        in_margin_[k].push_back(i);
      }
    }
  }

  // Nearest first (by the median depth in the box: a box a nearer object only cuts into is
  // mostly farther): an object in front of another claims its points inside the farther one's
  // box, up to a surface gap past its rear (a chair before a table), so that they do not pull
  // the farther one's front forward.
  claimed_.assign(observation.points.size(), 0);
  std::vector<std::pair<double, size_t>> order;  // (median depth, detection)
  for (size_t k = 0; k < n; ++k) {
    if (BoxDepths(k))
      order.emplace_back(Percentile(depths_, 0.5), k);
    else
      ++stats_.without_points;
  }
  std::sort(order.begin(), order.end());
  std::vector<std::optional<ObjectVolume>> built(n);
  for (const auto& [median_m, k] : order) {
    if (!BoxDepths(k)) {  // claimed by nearer objects
      ++stats_.without_points;
      continue;
    }
    const cv::Point2f& a_px = pinhole_px[2 * k];
    const cv::Point2f& b_px = pinhole_px[2 * k + 1];
    const double front_m = FrontDepth();
    const double rear_m = RearDepth(a_px, b_px, front_m);
    const PointsBetween between = CountBetween(k, observation, front_m, rear_m);
    if (between.on_floor > settings_.max_floor_share * (between.on_floor + between.above_floor)) {
      ++stats_.on_floor;  // a pattern on the floor (tiles the detector took for a bed)
      continue;
    }
    // A box the detector misplaced beside an object holds the floor and what lies beyond it,
    // and at most a point or two of the object.
    if (between.above_floor < settings_.min_points_in_box) {
      ++stats_.without_points;
      continue;
    }
    built[k] = Lift(observation.detections[k], observation, a_px, b_px, front_m, rear_m);
    Claim(k, front_m - kSurfaceGapM, rear_m + kSurfaceGapM);
  }
  for (std::optional<ObjectVolume>& volume : built) {
    if (!volume) continue;
    volumes.push_back(std::move(*volume));
    ++stats_.volumes;
  }
}

bool VolumeBuilder::BoxDepths(size_t k) {
  depths_.clear();
  for (uint32_t i : in_margin_[k]) {
    if (!claimed_[i]) depths_.push_back(cam_[i].z());
  }
  return static_cast<int>(depths_.size()) >= settings_.min_points_in_box;
}

VolumeBuilder::PointsBetween VolumeBuilder::CountBetween(size_t k,
                                                         const MapObservation& observation,
                                                         double front_m, double rear_m) const {
  PointsBetween between;
  for (uint32_t i : in_margin_[k]) {
    if (claimed_[i] || cam_[i].z() < front_m || cam_[i].z() > rear_m) continue;
    if (observation.points[i].position_world.z() < settings_.floor_clearance_m)
      ++between.on_floor;
    else
      ++between.above_floor;
  }
  return between;
}

double VolumeBuilder::FrontDepth() {
  return settings_.front_depth == "closest" ? *std::min_element(depths_.begin(), depths_.end())
                                            : Percentile(depths_, settings_.front_depth_percentile);
}

void VolumeBuilder::Claim(size_t k, double near_m, double far_m) {
  for (uint32_t i : in_box_[k]) {
    if (cam_[i].z() >= near_m && cam_[i].z() <= far_m) claimed_[i] = 1;
  }
}

Eigen::Vector3d VolumeBuilder::LiftPixel(const cv::Point2f& px, double z_m) const {
  return {(px.x - camera_.cx) * z_m / camera_.fx, (px.y - camera_.cy) * z_m / camera_.fy, z_m};
}

double VolumeBuilder::RearDepth(const cv::Point2f& a_px, const cv::Point2f& b_px,
                                double front_m) {
  const Eigen::Vector3d size = (LiftPixel(b_px, front_m) - LiftPixel(a_px, front_m)).cwiseAbs();
  const double paper_rear_m = front_m + (size.x() + size.y()) / 2;
  if (settings_.rear_depth == "paper") return paper_rear_m;
  if (settings_.rear_depth == "spread")
    return std::max(front_m + kMinDepthM,
                    Percentile(depths_, 1 - settings_.front_depth_percentile));
  return BoundedRear(front_m, paper_rear_m);
}

ObjectVolume VolumeBuilder::Lift(const Detection& detection, const MapObservation& observation,
                                 const cv::Point2f& a_px, const cv::Point2f& b_px,
                                 double front_m, double rear_m) const {
  const Eigen::Vector3d front_low = LiftPixel(a_px, front_m);
  const Eigen::Vector3d front_high = LiftPixel(b_px, front_m);
  // A right prism: the front face pushed back along the optical axis.
  std::array<Eigen::Vector3d, 8> corners_world;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d& xy = (c & 1) ? front_high : front_low;
    const double y = (c & 2) ? front_high.y() : front_low.y();
    const double z = (c & 4) ? rear_m : front_m;
    corners_world[static_cast<size_t>(c)] =
        observation.world_from_cam * Eigen::Vector3d(xy.x(), y, z);
  }
  // The box's sides turn with the camera's heading: x across the view, y along it.
  const Eigen::Vector3d axis_world = observation.world_from_cam.linear().col(2);
  const double yaw_rad = std::atan2(axis_world.y(), axis_world.x()) - M_PI / 2;
  ObjectVolume volume;
  volume.class_name = detection.class_name;
  volume.confidence = detection.confidence;
  volume.box = BoundingBox(corners_world.data(), corners_world.size(), yaw_rad);
  volume.first_seen_s = volume.last_seen_s = observation.t_s;
  volume.frame_index = observation.frame_index;
  volume.range_m = front_m;
  const cv::Rect2f& box = detection.box_px;
  const float bx = kBorderShare * static_cast<float>(camera_.width_px);
  const float by = kBorderShare * static_cast<float>(camera_.height_px);
  volume.cut_sides = static_cast<uint8_t>(
      (box.x <= bx ? ObjectVolume::kLeft : 0) |
      (box.x + box.width >= static_cast<float>(camera_.width_px) - bx ? ObjectVolume::kRight : 0) |
      (box.y <= by ? ObjectVolume::kTop : 0) |
      (box.y + box.height >= static_cast<float>(camera_.height_px) - by ? ObjectVolume::kBottom
                                                                        : 0));
  const BoxMembership inside(volume.box);
  for (const ObservedPoint& p : observation.points) {
    if (inside(p.position_world)) volume.point_ids.push_back(p.id);
  }
  std::sort(volume.point_ids.begin(), volume.point_ids.end());
  return volume;
}

}  // namespace amaius
