find_package(CLI11 2.1 REQUIRED)
add_executable(mosd_report mosd_report.cpp)
target_link_libraries(mosd_report PRIVATE scenekb::perception scenekb_perception_eval scenekb_warnings)
add_executable(perception_benchmark perception_benchmark.cpp)
target_link_libraries(perception_benchmark PRIVATE scenekb::perception scenekb_perception_eval scenekb_warnings
                      benchmark::benchmark)
target_compile_definitions(perception_benchmark PRIVATE
  SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
add_executable(linemod_threshold_study linemod_threshold_study.cpp)
target_link_libraries(linemod_threshold_study PRIVATE scenekb::perception scenekb_perception_eval scenekb_warnings
                      CLI11::CLI11)
add_executable(bop_lmo_report bop_lmo_report.cpp)
target_link_libraries(bop_lmo_report PRIVATE scenekb::perception scenekb_perception_eval scenekb_warnings)
target_compile_definitions(bop_lmo_report PRIVATE SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(stack_study stack_study.cpp)
target_link_libraries(stack_study PRIVATE scenekb::perception scenekb_perception_eval scenekb_warnings CLI11::CLI11)
target_compile_definitions(stack_study PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
add_executable(episode_benchmark episode_benchmark.cpp)
target_link_libraries(episode_benchmark PRIVATE scenekb::perception scenekb::kb scenekb_warnings
                      benchmark::benchmark)
target_compile_definitions(episode_benchmark PRIVATE
  SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
