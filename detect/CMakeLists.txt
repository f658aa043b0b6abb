amaius_library(amaius_detect
  SOURCES annotate.cc darknet_cfg.cc detection_metrics.cc detector_pool.cc model_files.cc
          yolo_detector.cc
  DEPS amaius_core opencv_dnn opencv_imgproc)
target_compile_definitions(amaius_detect PRIVATE AMAIUS_MODEL_DIR="${AMAIUS_MODEL_DIR}")

amaius_test(detect_test
  SOURCES darknet_cfg_test.cc detection_metrics_test.cc model_files_test.cc
  DEPS amaius_detect)

# Needs the models (scripts/fetch-models) and the real photos in shared data.
amaius_test(detector_model_test
  SOURCES yolo_detector_test.cc detector_accuracy_test.cc
  DEPS amaius_detect opencv_imgcodecs
  LABELS model)
