cmake_minimum_required(VERSION 3.25)
project(pellet VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PELLET_BUILD_TESTS "Build the test suite" ON)
option(PELLET_WERROR "Treat warnings as errors" OFF)
option(PELLET_NATIVE "Tune for this CPU (-march=native)" OFF)
option(PELLET_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(PELLET_FUZZ "Build the libFuzzer target of the scene loader (clang only)" OFF)

# Order matters (build-notes P2/P3): TBB from its config before anything that ships a FindTBB.
find_package(TBB 2021 CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus 3 CONFIG REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# pellet never reads errno after a math call; without this, every sqrt carries a cold call to
# the library for negative arguments, and that call's clobbered registers make GCC spill the
# contact kernels' live values to the stack (register pressure, not the square root, was their cost).
add_compile_options(-fno-math-errno)
# Nor does it read the floating-point exception flags; without this, GCC may not compute a
# division or square root that a select then discards, and the contact law (written with
# selects) would not vectorise over its batch of contacts.
add_compile_options(-fno-trapping-math)
# Every multiply and add rounded as written: GCC's default (-ffp-contract=fast) fuses them into
# FMAs wherever its inlining and scheduling happen to put them side by side, so a refactor that
# changes no arithmetic still moved the chaotic granular results at round-off (and the
# generated docs with them). No measurable cost (box 50k, plug bed;
# analysis/bench/results/2026-12-17-fp-contract-off.md).
add_compile_options(-ffp-contract=off)

add_library(pellet_warnings INTERFACE)
target_compile_options(pellet_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>
                       $<$<BOOL:${PELLET_WERROR}>:-Werror>)
if(PELLET_NATIVE)
  target_compile_options(pellet_warnings INTERFACE -march=native)
endif()
if(PELLET_FUZZ) # coverage instrumentation of all of pellet's code, not just the target
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(PELLET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PELLET_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(engine)
add_subdirectory(plugins)
add_subdirectory(fluid)
add_subdirectory(scenarios)
add_subdirectory(analysis)

if(PELLET_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# `cmake --install`: the pellet command and the package for user drag libraries.
install(EXPORT pelletTargets NAMESPACE pellet:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pellet)
configure_package_config_file(cmake/pelletConfig.cmake.in ${PROJECT_BINARY_DIR}/pelletConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pellet)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pelletConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pelletConfig.cmake ${PROJECT_BINARY_DIR}/pelletConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pellet)
