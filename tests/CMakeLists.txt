find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_library(pellet_test_support INTERFACE)
target_include_directories(pellet_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pellet_test_support INTERFACE PELLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

function(pellet_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pellet_scenarios pellet_test_support GTest::gtest_main pellet_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

pellet_test(test_engine
  engine/test_neighbors.cpp
  engine/test_determinism.cpp)
pellet_test(test_analysis analysis/test_bed.cpp analysis/test_shell.cpp)
target_link_libraries(test_analysis PRIVATE pellet_analysis hdf5::hdf5)
pellet_test(test_verification verification/test_verification.cpp)
target_link_libraries(test_verification PRIVATE pellet_verification)

add_executable(test_verification_long verification/test_verification_long.cpp)
target_link_libraries(test_verification_long PRIVATE pellet_verification GTest::gtest_main pellet_warnings)
gtest_discover_tests(test_verification_long DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS long)
pellet_test(test_scenarios
  scenarios/test_pipe.cpp
  scenarios/test_restart.cpp
  scenarios/test_bad_scenes.cpp
  scenarios/test_cli.cpp)
pellet_test(test_plugins
  plugins/test_insertion.cpp
  plugins/test_output.cpp)
target_link_libraries(test_plugins PRIVATE hdf5::hdf5)
target_compile_definitions(test_scenarios PRIVATE PELLET_BINARY="$<TARGET_FILE:pellet>")
add_dependencies(test_scenarios pellet)

# The scene loader's fuzzer (clang only; docs/fuzzing.md). Not built by default, not in CI.
if(PELLET_FUZZ)
  add_executable(fuzz_scene fuzz/fuzz_scene.cpp)
  target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_scene PRIVATE pellet_scenarios)
endif()
