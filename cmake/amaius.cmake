# Helpers shared by every module: warnings, sanitizers, unit tests, fuzz targets.

set(AMAIUS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wformat=2
    -Wno-missing-field-initializers -Werror)

if(AMAIUS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AMAIUS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Modest debug info keeps build folders small and backtraces useful.
add_compile_options($<$<CONFIG:Release>:-g1>)

# amaius_library(NAME SOURCES... DEPS...): one library target per module.
function(amaius_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${AMAIUS_WARNINGS})
endfunction()

# amaius_test(NAME SOURCES... DEPS... [LABELS...] [PROCESSORS N]): a GoogleTest binary registered
# with CTest; PROCESSORS for tests that need that many cores to themselves.
function(amaius_test name)
  cmake_parse_arguments(ARG "" "PROCESSORS" "SOURCES;DEPS;LABELS" ${ARGN})
  if(AMAIUS_FUZZ)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${AMAIUS_WARNINGS})
  target_compile_definitions(${name} PRIVATE
      AMAIUS_CONFIG_DIR="${AMAIUS_CONFIG_DIR}" AMAIUS_DATA_DIR="${AMAIUS_DATA_DIR}"
      AMAIUS_MODEL_DIR="${AMAIUS_MODEL_DIR}" AMAIUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_PROCESSORS)
    set(ARG_PROCESSORS 1)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" PROCESSORS ${ARG_PROCESSORS}
                       DISCOVERY_TIMEOUT 60)
endfunction()

# amaius_fuzzer(NAME SOURCE DEPS...): a libFuzzer target, built only with AMAIUS_FUZZ.
function(amaius_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT AMAIUS_FUZZ)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

include(GoogleTest)
