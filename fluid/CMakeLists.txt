# The coarse fluid plugin: the only part of pellet that needs OpenVDB (build-notes P1-P3:
# Boost by hand, TBB found before, module mode through Debian's FindOpenVDB).
list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
find_package(OpenVDB 10 REQUIRED)
find_package(SUNDIALS 6.4 CONFIG REQUIRED COMPONENTS arkode nvecserial sunlinsolspgmr sunlinsolband
             sunmatrixband)

add_library(pellet_fluid STATIC
  src/coupling.cpp
  src/coupling_step.cpp
  src/coupling_state.cpp
  src/drag_fluctuation.cpp
  src/drag_registry.cpp
  src/geometry.cpp
  src/grid.cpp
  src/models/axial.cpp
  src/models/plug.cpp
  src/models/volume_averaged.cpp
  src/models/volume_averaged_momentum.cpp
  src/models/volume_averaged_projection.cpp
  src/models/implicit_momentum.cpp
  src/models/k_epsilon.cpp
  src/fast_reductions.cpp
  src/exchange_layout.cpp
  src/filter_modes.cpp
  src/section_modes.cpp
  src/pressure.cpp
  src/multigrid.cpp
  src/void_fraction.cpp
  src/void_fraction_filter.cpp
  src/cfdem_schemes.cpp
  src/coupling_params.cpp)
add_library(pellet::fluid ALIAS pellet_fluid)
# The filter's section modes (a generalized eigenproblem, solved once at set-up) and the transforms
# by them (a dense product per layer, every fluid step) for the generic x86-64 instruction set:
# Eigen's kernels for another one (-march=native) sum in another order and fuse multiply-adds, so
# the last bits of every filtered fluid run's state would change with the CPU. Both files alike,
# so that the Eigen kernels they share are one definition.
set_source_files_properties(src/section_modes.cpp src/filter_modes.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
target_include_directories(pellet_fluid PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pellet_fluid PUBLIC pellet::engine PRIVATE Eigen3::Eigen OpenVDB::openvdb SUNDIALS::arkode SUNDIALS::nvecserial
                                                     SUNDIALS::sunlinsolspgmr SUNDIALS::sunlinsolband SUNDIALS::sunmatrixband ${CMAKE_DL_LIBS} pellet_warnings)

# The drag-law ABI, exported for user libraries built out of tree (plugins/example_drag).
add_library(pellet_drag_abi INTERFACE)
add_library(pellet::drag_abi ALIAS pellet_drag_abi)
set_target_properties(pellet_drag_abi PROPERTIES EXPORT_NAME drag_abi)
target_include_directories(pellet_drag_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS pellet_drag_abi EXPORT pelletTargets)
install(FILES include/pellet/fluid/drag_abi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pellet/fluid)
