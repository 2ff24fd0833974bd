cmake_minimum_required(VERSION 3.22)
# C as well: PCL's config loads VTK's, which needs FindMPI's C component.
project(scenekb_perception_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)  # the package asks for C++20 itself
find_package(scenekb REQUIRED COMPONENTS perception)
add_executable(perception_consumer main.cpp)
target_link_libraries(perception_consumer PRIVATE scenekb::perception)
