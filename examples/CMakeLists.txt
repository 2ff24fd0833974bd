add_executable(tower_cascade tower_cascade.cpp)
target_link_libraries(tower_cascade PRIVATE scenekb::engine scenekb_warnings)
