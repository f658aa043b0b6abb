# Benchmarks print figures; they never pass or fail on time. Run them with `make bench`.
foreach(name detector_bench decoder_bench render_bench)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE amaius_detect amaius_video amaius_sim opencv_imgcodecs
                        benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${AMAIUS_WARNINGS})
  target_compile_definitions(${name} PRIVATE AMAIUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

add_executable(sim_detection_rates sim_detection_rates.cc)
target_link_libraries(sim_detection_rates PRIVATE amaius_detect amaius_sim)
target_compile_options(sim_detection_rates PRIVATE ${AMAIUS_WARNINGS})
target_compile_definitions(sim_detection_rates PRIVATE AMAIUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(link_bench link_bench.cc)
target_link_libraries(link_bench PRIVATE amaius_tello amaius_bebop amaius_sim amaius_video)
target_compile_options(link_bench PRIVATE ${AMAIUS_WARNINGS})
target_compile_definitions(link_bench PRIVATE AMAIUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(name slam_bench slam_accuracy_bench)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE amaius_cli amaius_sim)
  target_compile_options(${name} PRIVATE ${AMAIUS_WARNINGS})
  target_compile_definitions(${name} PRIVATE AMAIUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AMAIUS_DATA_DIR="${AMAIUS_DATA_DIR}")
endforeach()

add_executable(mapping_bench mapping_bench.cc)
target_link_libraries(mapping_bench PRIVATE amaius_mapping benchmark::benchmark)
target_compile_options(mapping_bench PRIVATE ${AMAIUS_WARNINGS})

add_executable(mapping_accuracy_bench mapping_accuracy_bench.cc)
target_link_libraries(mapping_accuracy_bench PRIVATE amaius_cli amaius_sim)
target_compile_options(mapping_accuracy_bench PRIVATE ${AMAIUS_WARNINGS})
target_compile_definitions(mapping_accuracy_bench PRIVATE AMAIUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(survey_bench survey_bench.cc)
target_link_libraries(survey_bench PRIVATE amaius_cli amaius_sim)
target_compile_options(survey_bench PRIVATE ${AMAIUS_WARNINGS})
target_compile_definitions(survey_bench PRIVATE AMAIUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           AMAIUS_BINARY="$<TARGET_FILE:amaius>")
add_dependencies(survey_bench amaius)
