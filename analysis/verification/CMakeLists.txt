add_library(pellet_verification cases.cpp bed_cases.cpp)
target_include_directories(pellet_verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pellet_verification PRIVATE PELLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(pellet_verification PUBLIC pellet_scenarios PRIVATE pellet_warnings)

add_executable(pellet-verify report.cpp)
target_link_libraries(pellet-verify PRIVATE pellet_verification pellet_warnings)
