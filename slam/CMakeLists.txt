find_package(Ceres 2.1 REQUIRED)

amaius_library(amaius_slam
  SOURCES bundle_adjustment.cc cell_corners.cc initializer.cc local_mapper.cc loop_closer.cc map.cc matcher.cc
          orb_extractor.cc pose_fit.cc
          map_export.cc pose_graph.cc scale_graph.cc scale_watch.cc slam.cc telemetry_alignment.cc tracker.cc two_view_geometry.cc
  DEPS amaius_core Ceres::ceres spdlog::spdlog opencv_features2d opencv_calib3d opencv_imgproc Threads::Threads)

# Hamming distances: the POPCNT instruction (every x86-64 since 2008) instead of a library call.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(orb_extractor.cc PROPERTIES COMPILE_OPTIONS -mpopcnt)
endif()

amaius_test(slam_test
  SOURCES bundle_adjustment_test.cc cell_corners_test.cc loop_closer_test.cc map_test.cc orb_extractor_test.cc
          scale_graph_test.cc scale_watch_test.cc telemetry_alignment_test.cc two_view_test.cc
  DEPS amaius_slam opencv_imgcodecs)
