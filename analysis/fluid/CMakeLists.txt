add_library(pellet_fluid_cases STATIC fluid_cases.cpp)
target_include_directories(pellet_fluid_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pellet_fluid_cases PRIVATE PELLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(pellet_fluid_cases PUBLIC pellet_scenarios PRIVATE pellet_warnings)

add_executable(pellet-fluid-report report.cpp)
target_link_libraries(pellet-fluid-report PRIVATE pellet_fluid_cases pellet_warnings)
