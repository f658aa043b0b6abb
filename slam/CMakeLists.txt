find_package(Ceres 2.1 REQUIRED)

amaius_library(amaius_slam
  SOURCES bundle_adjustment.cc initializer.cc local_mapper.cc map.cc matcher.cc orb_extractor.cc
          map_export.cc slam.cc telemetry_alignment.cc tracker.cc two_view_geometry.cc
  DEPS amaius_core Ceres::ceres opencv_features2d opencv_calib3d opencv_imgproc Threads::Threads)
