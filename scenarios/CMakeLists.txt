add_library(pellet_scenarios src/scene.cpp src/table_check.cpp src/sweep_plan.cpp src/overrides.cpp src/session.cpp)
add_library(pellet::scenarios ALIAS pellet_scenarios)
target_include_directories(pellet_scenarios PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(pellet_scenarios PUBLIC pellet::plugins pellet::fluid PRIVATE tomlplusplus::tomlplusplus pellet_warnings)

add_executable(pellet src/main.cpp src/info.cpp src/sweep.cpp src/sweep_case.cpp)
target_link_libraries(pellet PRIVATE pellet_scenarios CLI11::CLI11 tomlplusplus::tomlplusplus hdf5::hdf5 pellet_warnings)
add_dependencies(pellet pellet-analyze) # `pellet analyze` runs it

# `mpirun -np K pellet sweep ...` spreads a sweep's cases over ranks; without MPI pellet still
# sweeps with --jobs on one machine.
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  target_compile_definitions(pellet PRIVATE PELLET_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX) # the C API only
  target_link_libraries(pellet PRIVATE MPI::MPI_C)
endif()

# The plot script of `pellet analyze --plots` lives beside the executable.
configure_file(${PROJECT_SOURCE_DIR}/analysis/plots/analyze_plots.py ${CMAKE_CURRENT_BINARY_DIR}/analyze_plots.py COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/analysis/plots/sweep_plots.py ${CMAKE_CURRENT_BINARY_DIR}/sweep_plots.py COPYONLY)
install(TARGETS pellet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/analyze_plots.py ${CMAKE_CURRENT_BINARY_DIR}/sweep_plots.py DESTINATION ${CMAKE_INSTALL_BINDIR})
