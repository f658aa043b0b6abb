amaius_library(amaius_core
  SOURCES camera_profile.cc coco_classes.cc config_reader.cc csv_file.cc detections_csv.cc labelled_boxes.cc
          flat_json.cc hungarian.cc logging.cc settings.cc telemetry_csv.cc tum_trajectory.cc umeyama.cc
  DEPS opencv_core Eigen3::Eigen yaml-cpp spdlog::spdlog Threads::Threads)
target_compile_definitions(amaius_core PRIVATE AMAIUS_CONFIG_DIR="${AMAIUS_CONFIG_DIR}")

amaius_test(core_test
  SOURCES bounded_queue_test.cc coco_classes_test.cc detections_csv_test.cc logging_test.cc
          hungarian_test.cc settings_test.cc telemetry_csv_test.cc umeyama_test.cc
  DEPS amaius_core)

amaius_fuzzer(config_fuzz SOURCES config_fuzz.cc DEPS amaius_core)
