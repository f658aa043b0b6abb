amaius_library(amaius_link SOURCES drone_link.cc link_monitor.cc DEPS amaius_core Boost::headers)

add_subdirectory(video)
add_subdirectory(tello)
add_subdirectory(bebop)
add_subdirectory(recording)
