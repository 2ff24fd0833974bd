# The hostile-input suite of the command line: generated inputs made to break it (see
# hostile_cli_test.cpp). The real executable is used where only a process can show the
# problem (a full disk, a closed stdout).
add_executable(hostile_cli_test hostile_cli_test.cpp)
target_link_libraries(hostile_cli_test PRIVATE scenekb_cli scenekb_warnings GTest::gtest
                      GTest::gtest_main GTest::gmock)
target_compile_definitions(hostile_cli_test PRIVATE SCENEKB_BINARY="$<TARGET_FILE:scenekb>")
add_dependencies(hostile_cli_test scenekb)
gtest_discover_tests(hostile_cli_test DISCOVERY_TIMEOUT 60)

# The input paths added with perception and the world model (hostile_inputs_test.cpp).
find_package(ZLIB REQUIRED)  # the test writes gzipped template files
add_executable(hostile_inputs_test hostile_inputs_test.cpp)
target_link_libraries(hostile_inputs_test PRIVATE scenekb_cli scenekb_warnings ZLIB::ZLIB GTest::gtest
                      GTest::gtest_main GTest::gmock)
target_compile_definitions(hostile_inputs_test PRIVATE
  SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
scenekb_add_gtest(hostile_inputs_test)
