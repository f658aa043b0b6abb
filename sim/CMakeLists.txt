amaius_library(amaius_sim
  SOURCES distorted_camera.cc flight.cc image_effects.cc mesh.cc object_photos.cc
          passage_geometry.cc rasterizer.cc scene.cc scene_mesh.cc still_flyover.cc
          survey_render.cc trajectory_metrics.cc
  DEPS amaius_core amaius_tello amaius_video opencv_imgproc opencv_imgcodecs opencv_calib3d)
target_compile_definitions(amaius_sim PRIVATE AMAIUS_DATA_DIR="${AMAIUS_DATA_DIR}")

amaius_test(sim_test
  SOURCES rasterizer_test.cc still_flyover_test.cc trajectory_metrics_test.cc
  DEPS amaius_sim)
