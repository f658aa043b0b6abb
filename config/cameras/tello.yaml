# DJI / Ryze Tello forward camera, 960x720 video stream (plumb-bob model).
# Intrinsics: the first public calibration in docs (fx 921.17, fy 919.02).
name: tello
width_px: 960
height_px: 720
fx: 921.170702
fy: 919.018377
cx: 459.904354
cy: 351.238301
distortion: [-0.033458, 0.105152, 0.001256, -0.006647, 0.0]  # k1 k2 p1 p2 k3
# Camera pose in the body frame (x forward, y left, z up). Camera axes (OpenCV): x right,
# y down, z forward, so the columns of the rotation are (-y, -z, x) of the body.
body_from_cam:
  rotation: [0, 0, 1,
             -1, 0, 0,
             0, -1, 0]
  translation_m: [0.04, 0.0, 0.01]  # lens ahead of and above the body centre
