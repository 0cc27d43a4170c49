# The C and C++ examples of rockcut. Build against an installed rockcut (`cargo xtask install
# --prefix DIR`), found the standard way:
#   cmake -S cpp-examples -B build -DCMAKE_PREFIX_PATH=DIR && cmake --build build
cmake_minimum_required(VERSION 3.16)
project(rockcut_examples LANGUAGES C CXX)

find_package(rockcut 0.2 CONFIG REQUIRED)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra -pedantic -Werror)

add_executable(lcm_rig lcm_rig.c)
target_link_libraries(lcm_rig PRIVATE rockcut::rockcut)

add_executable(api_misuse api_misuse.c)
target_link_libraries(api_misuse PRIVATE rockcut::rockcut m)

add_executable(lcm_rig_cpp lcm_rig.cpp)
target_link_libraries(lcm_rig_cpp PRIVATE rockcut::rockcut)
