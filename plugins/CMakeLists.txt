add_library(pellet_plugins
  src/builtin.cpp
  src/checkpoint.cpp
  src/file_insertion.cpp
  src/gravity.cpp
  src/hdf5_output.cpp
  src/insertion.cpp)
add_library(pellet::plugins ALIAS pellet_plugins)
target_include_directories(pellet_plugins PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_definitions(pellet_plugins PRIVATE PELLET_VERSION="${PROJECT_VERSION}")
target_link_libraries(pellet_plugins PUBLIC pellet::engine PRIVATE hdf5::hdf5 ZLIB::ZLIB pellet_warnings)
