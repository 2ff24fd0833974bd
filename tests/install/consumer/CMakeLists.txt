cmake_minimum_required(VERSION 3.22)
project(scenekb_consumer LANGUAGES CXX)
# The consumer's own default is C++17: the package's targets ask for C++20 themselves.
set(CMAKE_CXX_STANDARD 17)
find_package(scenekb REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE scenekb::engine scenekb::rules scenekb::kb)
# The installed rule file, found through the package.
target_compile_definitions(consumer PRIVATE TABLETOP_RULES="${scenekb_TABLETOP_RULES}")
