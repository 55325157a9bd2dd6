add_library(pellet_scenarios src/scene.cpp src/overrides.cpp src/session.cpp)
add_library(pellet::scenarios ALIAS pellet_scenarios)
target_include_directories(pellet_scenarios PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(pellet_scenarios PUBLIC pellet::plugins pellet::fluid PRIVATE tomlplusplus::tomlplusplus pellet_warnings)

add_executable(pellet src/main.cpp src/analyze.cpp)
target_link_libraries(pellet PRIVATE pellet_scenarios pellet_analysis CLI11::CLI11 pellet_warnings)

# The plot script of `pellet analyze --plots` lives beside the executable.
configure_file(${PROJECT_SOURCE_DIR}/analysis/plots/analyze_plots.py ${CMAKE_CURRENT_BINARY_DIR}/analyze_plots.py COPYONLY)
install(TARGETS pellet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/analyze_plots.py DESTINATION ${CMAKE_INSTALL_BINDIR})
