# The `scenekb` command: check, eval, explain, why-not, graph, replay and perceive, one file
# pair a command (cli.cpp keeps the table), with the tabletop domain's built-ins known. It
# spans components (rules, kb, perception), so it lives apart from them; as a library too, so
# that golden tests run it in-process. Arguments are parsed with CLI11.
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(scenekb_cli STATIC
  check_command.cpp
  cli.cpp
  eval_command.cpp
  experiment_command.cpp
  experiment_report.cpp
  experiment_runner.cpp
  experiment_trials.cpp
  explain_command.cpp
  kb_picture.cpp
  kb_text.cpp
  builtins_command.cpp
  graph_command.cpp
  run_limits.cpp
  loaded_rules.cpp
  perceive_command.cpp
  replay_command.cpp
  state_command.cpp
  stream_input.cpp
  rule_inputs.cpp
  run_command.cpp
  option_flags.cpp
  output_paths.cpp
  validators.cpp
)
target_include_directories(scenekb_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scenekb_cli PUBLIC scenekb::rules scenekb::kb scenekb::perception
                      CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json scenekb_warnings)
# `perceive` falls back to the rule file installed beside the program: the path from the
# installed binary's directory to the rules', so the prefix can be anywhere.
include(GNUInstallDirs)
file(RELATIVE_PATH SCENEKB_RULES_FROM_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${SCENEKB_INSTALL_RULES_DIR}")
target_compile_definitions(scenekb_cli PRIVATE
  SCENEKB_RULES_FROM_BINDIR="${SCENEKB_RULES_FROM_BINDIR}")
add_executable(scenekb main.cpp)
target_link_libraries(scenekb PRIVATE scenekb_cli scenekb_warnings)

if(SCENEKB_BUILD_TESTS)
  add_executable(cli_test test/cli_watch_test.cpp test/domain_builtins_test.cpp
                 test/perceive_test.cpp test/replay_test.cpp
                 test/run_test.cpp test/experiment_test.cpp)
  target_link_libraries(cli_test PRIVATE scenekb_cli scenekb_warnings GTest::gtest
                        GTest::gtest_main GTest::gmock)
  target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_test PRIVATE
    SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml"
    SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  scenekb_add_gtest(cli_test)
endif()
