add_subdirectory(video)
add_subdirectory(tello)
