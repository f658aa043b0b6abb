// Lifts each detection of a tracked frame into a bounding volume (the seed paper's §II-D): the
// map points whose pixels fall inside the box give the front depth Z0; the box corners lifted
// with x = (u - cx) z / fx, y = (v - cy) z / fy at Z0 give the front face; the rear depth comes
// from the paper's rule (Z0 plus the mean of the metric width and height), from the points'
// depth spread, or (default) the paper's rule cut at the points seen behind the object (a
// wall it stands against) and carried on along a surface that continues from the front. The prism
// goes to the world with world_from_cam and becomes a gravity-aligned box turned to the camera's
// heading; the map points inside it are associated with it. The frame's boxes are lifted
// nearest first, each claiming the points of its object, so that an object standing before
// another (a chair before a table) does not lend its points to the farther one's box.
#pragma once

#include <vector>

#include "core/camera_profile.h"
#include "core/settings.h"
#include "mapping/object_volume.h"
#include "mapping/observation.h"

namespace amaius {

struct VolumeStats {
  int64_t detections = 0;
  int64_t volumes = 0;
  int64_t without_points = 0;  // too few map points on the object in the box: no volume
  int64_t on_floor = 0;        // most of the box's points on the floor (z = 0): no volume
};

class VolumeBuilder {
 public:
  VolumeBuilder(const CameraProfile& camera, const MappingSettings& settings);

  // Appends one volume per detection that has enough points; counts the rest.
  void Build(const MapObservation& observation, std::vector<ObjectVolume>& volumes);
  const VolumeStats& stats() const { return stats_; }

 private:
  // The depths of box k's unclaimed points (less its margins), into depths_: enough?
  bool BoxDepths(size_t k);
  struct PointsBetween {
    int above_floor = 0, on_floor = 0;
  };
  // Box k's unclaimed points (less its margins) between the depths.
  PointsBetween CountBetween(size_t k, const MapObservation& observation, double front_m,
                             double rear_m) const;
  double FrontDepth();                                      // of depths_
  double BoundedRear(double front_m, double paper_rear_m);  // sorts depths_
  Eigen::Vector3d LiftPixel(const cv::Point2f& px, double z_m) const;  // pinhole pixel
  // By rear_depth, from the box's corners (a top left, b bottom right) and depths_.
  double RearDepth(const cv::Point2f& a_px, const cv::Point2f& b_px, double front_m);
  ObjectVolume Lift(const Detection& detection, const MapObservation& observation,
                    const cv::Point2f& a_px, const cv::Point2f& b_px, double front_m,
                    double rear_m) const;
  void Claim(size_t k, double near_m, double far_m);  // box k's points between the depths

  CameraProfile camera_;
  MappingSettings settings_;
  VolumeStats stats_;
  std::vector<double> depths_;        // scratch
  std::vector<Eigen::Vector3d> cam_;  // scratch: the frame's points in the camera frame
  std::vector<char> claimed_;         // scratch: points of an object nearer than the one lifted
  std::vector<std::vector<uint32_t>> in_box_, in_margin_;  // scratch: each box's points
};

}  // namespace amaius
