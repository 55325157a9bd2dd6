# A user's drag law for pellet, built out of tree against an installed pellet:
#   cmake -S plugins/example_drag -B build-drag -DCMAKE_PREFIX_PATH=/where/pellet/is/installed
#   cmake --build build-drag
# then name build-drag/libexample_drag.so in a scene: [fluid] drag_library = "...".
cmake_minimum_required(VERSION 3.25)
project(example_drag LANGUAGES C)

find_package(pellet 0.1 CONFIG REQUIRED)

add_library(example_drag MODULE example_drag.c)
target_link_libraries(example_drag PRIVATE pellet::drag_abi m) # libm: the law calls pow()
target_compile_options(example_drag PRIVATE -Wall -Wextra -O2)
