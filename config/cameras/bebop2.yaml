# Parrot Bebop 2 front camera, 856x480 ARStream2 video (plumb-bob model, after the drone's own
# fisheye correction and stabilisation).
name: bebop2
width_px: 856
height_px: 480
fx: 537.292878
fy: 527.000348
cx: 427.331854
cy: 240.226888
distortion: [0.004974, -0.000130, -0.001212, 0.002192, 0.0]  # k1 k2 p1 p2 k3
# Camera pose in the body frame (x forward, y left, z up); the stabilised view looks level
# ahead (camera tilt 0).
body_from_cam:
  rotation: [0, 0, 1,
             -1, 0, 0,
             0, -1, 0]
  translation_m: [0.09, 0.0, 0.0]  # camera in the nose
# The detector's network input for these 16:9 frames: the model's 320x320, letterboxed, would
# leave 44 % of it padding; 448x256 fills it, objects 1.4 times as large, in about the same time
# (detector_bench: 24 ms a frame, the Tello's at 320x320 22 ms).
detector_input_px: [448, 256]
