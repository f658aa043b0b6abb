// How each ground-truth object appears in a rendered frame: the box around its visible part,
// how much of it is visible, and how far it is.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "core/camera_profile.h"
#include "sim/scene.h"

namespace amaius {

struct ObjectView {
  int object = 0;                 // index in the scene's objects
  double visible_fraction = 0;    // of its camera-facing surface: in the image and unoccluded
  double distance_m = 0;          // camera centre to object centre
  cv::Rect2f box_px;              // around the visible surface samples (empty when none)
};

// depth_m is the rendered depth of the frame (the profile's distorted image, 0 = nothing).
std::vector<ObjectView> ViewObjects(const Scene& scene, const CameraProfile& camera,
                                    const Eigen::Isometry3d& world_from_cam, const cv::Mat& depth_m);

}  // namespace amaius
