add_library(pellet_engine
  src/material.cpp
  src/params.cpp
  src/particle_store.cpp
  src/placement.cpp
  src/registry.cpp
  src/run.cpp
  src/timestep.cpp
  src/walls.cpp
  src/world.cpp
  src/neighbors.cpp
  src/contact_forces.cpp
  src/integration.cpp
  src/diagnostics.cpp)
add_library(pellet::engine ALIAS pellet_engine)
target_include_directories(pellet_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pellet_engine PUBLIC TBB::tbb PRIVATE pellet_warnings)
