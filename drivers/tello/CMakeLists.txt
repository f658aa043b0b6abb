amaius_library(amaius_tello SOURCES tello_link.cc tello_state.cc DEPS amaius_core amaius_link)

amaius_test(tello_test SOURCES tello_state_test.cc DEPS amaius_tello)

amaius_fuzzer(tello_state_fuzz SOURCES tello_state_fuzz.cc DEPS amaius_tello)
