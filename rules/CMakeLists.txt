# scenekb::rules — the rule language: YAML rule files (yaml-cpp) checked and compiled to
# scenekb::engine rules, with diagnostics that point at the text; facts files in YAML or JSON
# lines (nlohmann/json). Depends on the engine, yaml-cpp and nlohmann/json, all private: no
# header here includes them. The `scenekb` command is in ../cli.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(scenekb_rules
  src/compile.cpp
  src/compile_expressions.cpp
  src/compile_groups.cpp
  src/compile_records.cpp
  src/compile_updates.cpp
  src/diagnostics.cpp
  src/document.cpp
  src/facts_file.cpp
  src/json_facts.cpp
  src/live_rules.cpp
  src/loader.cpp
  src/parser.cpp
  src/syntax_text.cpp
  src/one_line_rule.cpp
  src/query.cpp
  src/read_file.cpp
  src/yaml_text.cpp
)
add_library(scenekb::rules ALIAS scenekb_rules)
target_include_directories(scenekb_rules PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(scenekb_rules PUBLIC scenekb::engine
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json scenekb_warnings)
target_compile_features(scenekb_rules PUBLIC cxx_std_20)  # as engine/CMakeLists.txt says
set_target_properties(scenekb_rules PROPERTIES OUTPUT_NAME scenekb_rules EXPORT_NAME rules)

# libFuzzer targets (clang only): the rule loader, the facts reader, the atom and item parsers,
# and the whole eval path. Configure with CC=clang CXX=clang++ -DSCENEKB_BUILD_FUZZERS=ON
# -DSCENEKB_SANITIZE=address,undefined; scripts/fuzz builds and runs them.
if(SCENEKB_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SCENEKB_BUILD_FUZZERS needs clang (libFuzzer)")
  endif()
  foreach(target loader facts atom eval)
    add_executable(rules_${target}_fuzzer fuzz/${target}_fuzzer.cpp)
    target_compile_options(rules_${target}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_options(rules_${target}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_include_directories(rules_${target}_fuzzer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(rules_${target}_fuzzer PRIVATE scenekb::rules scenekb_warnings)
  endforeach()
endif()

if(SCENEKB_BUILD_TESTS)
  add_subdirectory(test)
endif()
