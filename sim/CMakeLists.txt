amaius_library(amaius_sim
  SOURCES distorted_camera.cc mesh.cc rasterizer.cc still_flyover.cc trajectory_metrics.cc
  DEPS amaius_core opencv_imgproc opencv_calib3d)

amaius_test(sim_test
  SOURCES rasterizer_test.cc still_flyover_test.cc trajectory_metrics_test.cc
  DEPS amaius_sim)
