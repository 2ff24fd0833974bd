foreach(test geometry_test builtins_test observation_stream_test world_model_test
             world_model_rule_file_test identity_property_test long_run_test
             planner_interface_test state_test)
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE scenekb::kb scenekb_warnings GTest::gtest GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60)
endforeach()
target_compile_definitions(world_model_test PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml"
  SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(world_model_rule_file_test PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml"
  SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(identity_property_test PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
target_compile_definitions(long_run_test PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
target_compile_definitions(planner_interface_test PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
target_compile_definitions(state_test PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml"
  SCENEKB_STATE_EXPECTED="${CMAKE_CURRENT_SOURCE_DIR}/expected"
  SCENEKB_STATE_SCHEMA="${PROJECT_SOURCE_DIR}/docs/state.schema.json"
  SCENEKB_BLOCKSWORLD_LP="${PROJECT_SOURCE_DIR}/examples/planning/blocksworld.lp")
target_include_directories(state_test PRIVATE ${PROJECT_SOURCE_DIR}/examples)
