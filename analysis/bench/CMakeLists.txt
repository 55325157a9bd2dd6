add_executable(pellet-stability stability.cpp)
target_link_libraries(pellet-stability PRIVATE pellet::engine pellet_warnings)
