// The 640x480 pinhole camera (f 500 px, no distortion) of the SLAM's synthetic unit tests.
#pragma once

#include "core/camera_profile.h"
#include "slam/pinhole.h"

namespace amaius::slam::test_camera {

inline const Pinhole kCamera{500, 500, 320, 240, {0, 0}, {640, 480}};

inline CameraProfile Profile() {
  CameraProfile camera;
  camera.width_px = 640;
  camera.height_px = 480;
  camera.fx = camera.fy = 500;
  camera.cx = 320;
  camera.cy = 240;
  return camera;
}

}  // namespace amaius::slam::test_camera
