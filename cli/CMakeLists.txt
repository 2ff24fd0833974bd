# The `scenekb` command: check, eval, explain, why-not, graph and replay over rule files, with
# the tabletop domain's built-ins known, and perceive over camera frames. It spans components
# (rules, kb, perception), so it lives apart from them; as a library too, so that golden tests
# run it in-process. Arguments are parsed with
# CLI11.
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(scenekb_cli STATIC cli.cpp perceive.cpp replay.cpp validators.cpp)
target_include_directories(scenekb_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${PROJECT_SOURCE_DIR}/rules/src)
target_link_libraries(scenekb_cli PUBLIC scenekb::rules scenekb::kb scenekb::perception
                      PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json scenekb_warnings)
# `perceive` falls back to the installed rule file when rules/tabletop.yaml is not at hand.
include(GNUInstallDirs)
target_compile_definitions(scenekb_cli PRIVATE
  SCENEKB_INSTALLED_RULES_DIR="${CMAKE_INSTALL_FULL_DATADIR}/scenekb/rules")
add_executable(scenekb main.cpp)
target_link_libraries(scenekb PRIVATE scenekb_cli scenekb_warnings)

if(SCENEKB_BUILD_TESTS)
  add_executable(cli_test test/cli_watch_test.cpp test/domain_builtins_test.cpp
                 test/perceive_test.cpp test/replay_test.cpp)
  target_link_libraries(cli_test PRIVATE scenekb_cli scenekb_warnings GTest::gtest
                        GTest::gtest_main GTest::gmock)
  target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_test PRIVATE
    SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml"
    SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  scenekb_add_gtest(cli_test)
endif()
