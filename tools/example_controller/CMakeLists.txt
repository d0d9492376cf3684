# A user's own controller, built against an installed naowalk: find_package(naowalk).
cmake_minimum_required(VERSION 3.22)
project(naowalk_example_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(naowalk REQUIRED)
add_executable(sway_controller sway_controller.cc)
target_link_libraries(sway_controller PRIVATE naowalk::naowalk_loop)
target_compile_definitions(sway_controller PRIVATE NAOWALK_DATA_DIR="${naowalk_DATA_DIR}")

# The installed optimiser and walk-tuning library: CMA-ES tunes the step of a short walk.
add_executable(tune_step_length tune_step_length.cc)
target_link_libraries(tune_step_length PRIVATE naowalk::naowalk_walk_tuning)
target_compile_definitions(tune_step_length PRIVATE NAOWALK_DATA_DIR="${naowalk_DATA_DIR}")
