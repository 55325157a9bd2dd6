find_package(CGAL 5.5 REQUIRED) # last: it changes CMAKE_MODULE_PATH (build-notes P3)
add_library(pellet_analysis src/output_file.cpp src/bed.cpp src/shell.cpp src/regime.cpp src/periodic_delaunay.cpp src/profiles.cpp)
add_library(pellet::analysis ALIAS pellet_analysis)
target_include_directories(pellet_analysis PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pellet_analysis PUBLIC pellet::engine PRIVATE pellet::plugins hdf5::hdf5 CGAL::CGAL pellet_warnings)

add_subdirectory(verification)
add_subdirectory(bench)
add_subdirectory(fluid)

# pellet-analyze, which `pellet analyze` runs: it sits beside pellet (with the plot script).
add_executable(pellet-analyze cli/main.cpp cli/analyze.cpp)
target_link_libraries(pellet-analyze PRIVATE pellet_analysis pellet_scenarios CLI11::CLI11 pellet_warnings)
set_target_properties(pellet-analyze PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/scenarios)
install(TARGETS pellet-analyze RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
