amaius_library(amaius_sim
  SOURCES still_flyover.cc trajectory_metrics.cc
  DEPS amaius_core opencv_imgproc)

amaius_test(sim_test SOURCES still_flyover_test.cc trajectory_metrics_test.cc DEPS amaius_sim)
