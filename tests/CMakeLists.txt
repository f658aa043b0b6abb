# Integration tests: the built binaries end to end.
amaius_test(cli_integration_test
  SOURCES cli_test.cc
  DEPS amaius_detect amaius_video amaius_core
  LABELS integration)
target_compile_definitions(cli_integration_test PRIVATE AMAIUS_BINARY="$<TARGET_FILE:amaius>")
add_dependencies(cli_integration_test amaius)

amaius_test(tello_link_test
  SOURCES tello_link_test.cc
  DEPS amaius_tello amaius_sim amaius_video
  LABELS integration)

amaius_test(record_replay_test
  SOURCES record_replay_test.cc
  DEPS amaius_sim amaius_recording amaius_video
  LABELS integration)
target_compile_definitions(record_replay_test PRIVATE AMAIUS_BINARY="$<TARGET_FILE:amaius>")
add_dependencies(record_replay_test amaius)
