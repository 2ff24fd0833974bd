# One executable for the rule language's unit tests: they are many and small, and each
# executable costs a link.
add_executable(rules_test
  diagnostics_test.cpp
  live_rules_test.cpp
  loader_test.cpp
  parser_test.cpp
  property_test.cpp
  round_trip_test.cpp
  yaml_text_test.cpp
)
target_link_libraries(rules_test PRIVATE scenekb::rules scenekb_warnings GTest::gtest GTest::gtest_main GTest::gmock)
target_include_directories(rules_test PRIVATE ${PROJECT_SOURCE_DIR}/rules/src)
gtest_discover_tests(rules_test DISCOVERY_TIMEOUT 60)
