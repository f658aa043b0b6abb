amaius_library(amaius_cli
  SOURCES cli_common.cc client_command.cc command_line.cc detect_command.cc drone_links.cc eval_command.cc link_commands.cc map_command.cc map_runner.cc
          finalize_command.cc progress_line.cc sim_command.cc slam_command.cc map_deltas.cc map_server.cc sd_notify.cc telemetry_sender.cc slam_runner.cc survey_command.cc survey_journal.cc survey_eval.cc survey_pipeline.cc survey_recovery.cc tracked_views.cc
  DEPS amaius_core amaius_video amaius_detect amaius_slam amaius_mapping amaius_sim amaius_tello amaius_bebop amaius_recording amaius_journal opencv_imgcodecs)

add_executable(amaius amaius_main.cc)
target_link_libraries(amaius PRIVATE amaius_cli)
target_compile_options(amaius PRIVATE ${AMAIUS_WARNINGS})
target_compile_definitions(amaius PRIVATE AMAIUS_VERSION="${PROJECT_VERSION}")

add_executable(amaiusd amaiusd_main.cc)
target_link_libraries(amaiusd PRIVATE amaius_cli)
target_compile_options(amaiusd PRIVATE ${AMAIUS_WARNINGS})

amaius_test(cli_test SOURCES command_line_test.cc map_server_test.cc sd_notify_test.cc survey_journal_test.cc telemetry_sender_test.cc tracked_views_test.cc DEPS amaius_cli)
