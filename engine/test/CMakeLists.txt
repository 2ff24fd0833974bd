set(SCENEKB_ENGINE_TESTS
  aggregate_test
  atom_parser_test
  band_test
  change_set_test
  derived_band_test
  plan_description_test
  engine_premise_test
  explain_test
  failure_injection_test
  hostile_api_test
  join_order_test
  functional_test
  grid_scan_test
  negation_test
  program_test
  property_test
  quick_start_test
  range_index_test
  recursion_test
  shaped_test_test
  rule_management_test
  stratification_test
  tower_cascade_test
  update_rule_test
  what_if_test
  why_not_test
)
foreach(test ${SCENEKB_ENGINE_TESTS})
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE scenekb::engine scenekb_warnings GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${test} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60)
endforeach()
# White-box: the shaped-test fast path against the stack machine, through internal headers.
target_include_directories(shaped_test_test PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_include_directories(range_index_test PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
