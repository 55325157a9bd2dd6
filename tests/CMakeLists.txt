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
  engine/test_determinism.cpp
  engine/test_contact_batch.cpp
  engine/test_integrator.cpp
  engine/test_probes.cpp
  engine/test_kicks.cpp
  engine/test_timescales.cpp)
target_include_directories(test_engine PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
pellet_test(test_analysis analysis/test_bed.cpp analysis/test_shell.cpp analysis/test_profiles.cpp)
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
  scenarios/test_cli.cpp
  scenarios/test_sweep.cpp)
pellet_test(test_plugins
  plugins/test_insertion.cpp
  plugins/test_output.cpp)
target_link_libraries(test_plugins PRIVATE hdf5::hdf5 ZLIB::ZLIB)
target_compile_definitions(test_scenarios PRIVATE PELLET_BINARY="$<TARGET_FILE:pellet>")
add_dependencies(test_scenarios pellet)
# The smoke sweep with --jobs 2 and under mpirun -np 2: the same results.csv (but the wall
# times), and a second run that resumes without running a case. Long: MPI is not run under the
# sanitizers.
find_package(MPI COMPONENTS C)
# The committed state hashes (tests/data/state_hashes.txt): kept, or updated with a reason.
add_test(NAME StateHashesAreTheCommittedOnes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/state_hashes.sh $<TARGET_FILE:pellet> ${PROJECT_SOURCE_DIR})
set_tests_properties(StateHashesAreTheCommittedOnes PROPERTIES TIMEOUT 600)

if(MPI_C_FOUND)
  add_test(NAME SweepUnderMpiMatchesJobs
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/sweep_mpi.sh $<TARGET_FILE:pellet> ${MPIEXEC_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/scenarios/study/sweeps/smoke.toml)
  set_tests_properties(SweepUnderMpiMatchesJobs PROPERTIES LABELS long TIMEOUT 600)
endif()

# The scene loader's fuzzer (clang only; docs/fuzzing.md). Not built by default; CI builds it
# with scripts/fuzz.sh and runs it on the seed scenes.
if(PELLET_FUZZ)
  add_executable(fuzz_scene fuzz/fuzz_scene.cpp)
  target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_scene PRIVATE pellet_scenarios)
endif()

# The fluid plugin: drag laws, grid and void fraction, coupling. The internals in fluid/src
# are tested directly.
add_library(bad_drag_version MODULE fluid/bad_drag_version.c)
add_library(bad_drag_nosymbol MODULE fluid/bad_drag_nosymbol.c)
add_library(version1_drag MODULE fluid/version1_drag.c)
foreach(lib bad_drag_version bad_drag_nosymbol version1_drag)
  target_include_directories(${lib} PRIVATE ${PROJECT_SOURCE_DIR}/fluid/include)
endforeach()
pellet_test(test_fluid
  fluid/test_drag.cpp
  fluid/test_drag_fluctuation.cpp
  fluid/test_exchange_layout.cpp
  fluid/test_fluid_scene.cpp
  fluid/test_void_fraction.cpp
  fluid/test_pressure.cpp)
target_link_libraries(test_fluid PRIVATE pellet_fluid)
target_include_directories(test_fluid PRIVATE ${PROJECT_SOURCE_DIR}/fluid/src)
# Coupled runs of seconds of simulated time: label long (not in the sanitizer build).
add_executable(test_fluid_long fluid/test_coupling.cpp fluid/test_study_scenes.cpp fluid/test_volume_averaged.cpp)
target_link_libraries(test_fluid_long PRIVATE pellet_fluid_cases pellet_scenarios pellet_fluid pellet_test_support hdf5::hdf5 GTest::gtest_main pellet_warnings)
gtest_discover_tests(test_fluid_long DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS long)
target_compile_definitions(test_fluid PRIVATE PELLET_BAD_DRAG_VERSION="$<TARGET_FILE:bad_drag_version>"
                                              PELLET_BAD_DRAG_NOSYMBOL="$<TARGET_FILE:bad_drag_nosymbol>"
                                              PELLET_VERSION1_DRAG="$<TARGET_FILE:version1_drag>")
add_dependencies(test_fluid bad_drag_version bad_drag_nosymbol version1_drag)
# The out-of-tree drag library: install, build plugins/example_drag against the package, load it.
add_executable(test_example_drag fluid/test_example_drag.cpp)
target_link_libraries(test_example_drag PRIVATE pellet_scenarios pellet_fluid GTest::gtest_main pellet_warnings)
target_include_directories(test_example_drag PRIVATE ${PROJECT_SOURCE_DIR}/scenarios/src)
add_test(NAME ExampleDragLibrary
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fluid/example_drag.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:test_example_drag>)

# The drag laws' golden table is the output of its generator (an independent implementation).
add_test(NAME DragGoldenTableIsCurrent
         COMMAND sh -c "/usr/bin/python3 '${PROJECT_SOURCE_DIR}/analysis/verification/drag_golden.py' | diff - '${PROJECT_SOURCE_DIR}/tests/data/drag_golden.csv'")
