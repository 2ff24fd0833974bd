add_executable(tower_cascade tower_cascade.cpp)
target_link_libraries(tower_cascade PRIVATE scenekb::engine scenekb_warnings)
target_include_directories(tower_cascade PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
