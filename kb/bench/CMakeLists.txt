add_executable(world_model_benchmark world_model_benchmark.cpp)
target_link_libraries(world_model_benchmark PRIVATE scenekb::kb scenekb_warnings benchmark::benchmark)
target_compile_definitions(world_model_benchmark PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")

add_executable(planner_benchmark planner_benchmark.cpp)
target_link_libraries(planner_benchmark PRIVATE scenekb::kb scenekb_warnings benchmark::benchmark)
target_compile_definitions(planner_benchmark PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
