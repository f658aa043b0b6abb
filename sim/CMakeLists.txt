amaius_library(amaius_sim
  SOURCES distorted_camera.cc drone_telemetry.cc flight.cc image_effects.cc map_file.cc
          map_metrics.cc mesh.cc object_photos.cc
          object_visibility.cc oracle_detector.cc passage_geometry.cc rasterizer.cc scene.cc scene_mesh.cc still_flyover.cc
          surface_points.cc survey_render.cc tello_emulator.cc bebop_emulator.cc emulated_flight.cc fault_injector.cc
          trajectory_metrics.cc video_blackout.cc
  DEPS amaius_core amaius_mapping amaius_recording amaius_tello amaius_bebop amaius_video Boost::headers opencv_imgproc opencv_imgcodecs opencv_calib3d)
target_compile_definitions(amaius_sim PRIVATE AMAIUS_DATA_DIR="${AMAIUS_DATA_DIR}")

amaius_test(sim_test
  SOURCES drone_telemetry_test.cc emulated_flight_test.cc map_metrics_test.cc object_visibility_test.cc passage_geometry_test.cc
          fault_injector_test.cc rasterizer_test.cc scene_test.cc
          still_flyover_test.cc trajectory_metrics_test.cc
  DEPS amaius_sim)

# Renders real frames of the built-in scenes: slower, and needs the shared data.
amaius_test(sim_render_test SOURCES rendered_features_test.cc survey_render_test.cc DEPS amaius_sim opencv_features2d
            LABELS integration)
