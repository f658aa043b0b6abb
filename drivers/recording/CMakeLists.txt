amaius_library(amaius_recording SOURCES recording.cc replayer.cc DEPS amaius_core)

amaius_test(recording_test SOURCES recording_test.cc DEPS amaius_recording)
