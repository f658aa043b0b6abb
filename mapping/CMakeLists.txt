amaius_library(amaius_mapping
  SOURCES accessibility.cc floor_plane.cc footprint_votes.cc object_map.cc occupancy_grid.cc oriented_box.cc refinement.cc
          floorplan.cc map_exports.cc room_axes.cc survey_mapper.cc volume_builder.cc wall_pieces.cc
          floor_under.cc skeleton.cc
  DEPS amaius_core opencv_imgproc opencv_imgcodecs opencv_calib3d)

amaius_test(mapping_test SOURCES mapping_test.cc room_axes_test.cc skeleton_test.cc wall_pieces_test.cc floor_under_test.cc DEPS amaius_mapping opencv_imgcodecs)
