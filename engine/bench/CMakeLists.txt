add_executable(engine_benchmark engine_benchmark.cpp)
target_link_libraries(engine_benchmark PRIVATE scenekb::engine scenekb_warnings benchmark::benchmark)
target_include_directories(engine_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/examples)

add_executable(scale_benchmark scale_benchmark.cpp)
target_link_libraries(scale_benchmark PRIVATE scenekb::engine scenekb_warnings benchmark::benchmark)

add_executable(shape_benchmark shape_benchmark.cpp)
target_link_libraries(shape_benchmark PRIVATE scenekb::engine scenekb_warnings benchmark::benchmark)
