# Integration tests: the built binaries end to end.
amaius_test(cli_integration_test
  SOURCES cli_test.cc
  DEPS amaius_detect amaius_video amaius_core
  LABELS integration)
target_compile_definitions(cli_integration_test PRIVATE AMAIUS_BINARY="$<TARGET_FILE:amaius>")
add_dependencies(cli_integration_test amaius)

amaius_test(tello_link_test
  SOURCES tello_link_test.cc
  DEPS amaius_tello amaius_sim amaius_video amaius_recording
  LABELS integration)

amaius_test(bebop_link_test
  SOURCES bebop_link_test.cc
  DEPS amaius_bebop amaius_sim amaius_video amaius_recording
  LABELS integration)

amaius_test(record_replay_test
  SOURCES record_replay_test.cc
  DEPS amaius_sim amaius_recording amaius_video
  LABELS integration)
target_compile_definitions(record_replay_test PRIVATE AMAIUS_BINARY="$<TARGET_FILE:amaius>")
add_dependencies(record_replay_test amaius)

# The live surveys (here, and the crash-recovery and link-fault tests) run in real time and take
# both cores: ctest runs nothing beside them.
amaius_test(survey_test
  SOURCES survey_test.cc
  DEPS amaius_sim amaius_journal
  LABELS integration
  PROCESSORS 2)
target_compile_definitions(survey_test PRIVATE AMAIUS_BINARY="$<TARGET_FILE:amaius>")
add_dependencies(survey_test amaius)

add_test(NAME Systemd.UnitVerifies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_unit_test.sh ${CMAKE_BINARY_DIR}/systemd/amaiusd.service
                 $<TARGET_FILE:amaiusd> ${CMAKE_CURRENT_BINARY_DIR}/systemd)
set_tests_properties(Systemd.UnitVerifies PROPERTIES LABELS integration SKIP_RETURN_CODE 77)

# Independent npm clients against each emulator in its own network namespace (needs root;
# skipped with a message otherwise).
if(NOT AMAIUS_FUZZ AND NOT AMAIUS_SANITIZE)
  add_test(NAME TelloPeers.NpmClientsAndRecordAtTheDronesAddress
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/peers/tello_peers_test.sh $<TARGET_FILE:amaius>
                   ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(TelloPeers.NpmClientsAndRecordAtTheDronesAddress PROPERTIES
                       LABELS integration SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 300)
  add_test(NAME BebopPeers.NodeBebopAndRecordAtTheDronesAddress
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/peers/bebop_peers_test.sh $<TARGET_FILE:amaius>
                   ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(BebopPeers.NodeBebopAndRecordAtTheDronesAddress PROPERTIES
                       LABELS integration SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 300)
endif()

# The SLAM on KITTI 07, the stationary EuRoC excerpt and a simulated flight.
amaius_test(slam_datasets_test
  SOURCES slam_datasets_test.cc
  DEPS amaius_cli amaius_sim
  LABELS integration)

amaius_test(mapping_flight_test
  SOURCES mapping_flight_test.cc
  DEPS amaius_cli amaius_sim
  LABELS integration)

amaius_test(crash_recovery_test
  SOURCES crash_recovery_test.cc
  DEPS amaius_sim amaius_journal yaml-cpp
  LABELS integration
  PROCESSORS 2)
target_compile_definitions(crash_recovery_test PRIVATE AMAIUS_BINARY="$<TARGET_FILE:amaius>"
                           AMAIUSD_BINARY="$<TARGET_FILE:amaiusd>")
add_dependencies(crash_recovery_test amaius amaiusd)

amaius_test(survey_faults_test
  SOURCES survey_faults_test.cc
  DEPS amaius_cli amaius_sim yaml-cpp
  LABELS integration
  PROCESSORS 2)
target_compile_definitions(survey_faults_test PRIVATE AMAIUS_BINARY="$<TARGET_FILE:amaius>")
add_dependencies(survey_faults_test amaius)

# Needs the models (scripts/fetch-models) and the labelled photos in shared data.
amaius_test(scene_photos_test
  SOURCES scene_photos_test.cc
  DEPS amaius_sim amaius_detect opencv_imgcodecs
  LABELS model)
