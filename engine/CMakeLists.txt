# scenekb::engine — the domain-free rule engine with truth maintenance. Depends on nothing but
# the standard library and Boost.Graph (header-only parts).
add_library(scenekb_engine
  src/atom_parser.cpp
  src/bands.cpp
  src/builtins.cpp
  src/change_set.cpp
  src/compile.cpp
  src/compile_update.cpp
  src/dependency_graph.cpp
  src/describe_plans.cpp
  src/engine.cpp
  src/engine_impl.cpp
  src/errors.cpp
  src/explain.cpp
  src/expr.cpp
  src/match.cpp
  src/option_problems.cpp
  src/literal_variables.cpp
  src/planner.cpp
  src/predicate_checkpoint.cpp
  src/premises.cpp
  src/program.cpp
  src/program_eval.cpp
  src/aggregates.cpp
  src/join_cost.cpp
  src/propagate.cpp
  src/replan.cpp
  src/rule.cpp
  src/shaped_test.cpp
  src/store.cpp
  src/stratify.cpp
  src/syntax.cpp
  src/term.cpp
  src/text.cpp
  src/transaction.cpp
  src/update_history.cpp
  src/updates.cpp
  src/what_if.cpp
  src/why_not.cpp
)
add_library(scenekb::engine ALIAS scenekb_engine)
target_include_directories(scenekb_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(scenekb_engine PUBLIC Boost::headers PRIVATE scenekb_warnings)
# The public headers are C++20 (concepts, <span>, defaulted comparisons): a consumer whose
# own default is older compiles them as C++20 too.
target_compile_features(scenekb_engine PUBLIC cxx_std_20)
set_target_properties(scenekb_engine PROPERTIES OUTPUT_NAME scenekb_engine EXPORT_NAME engine)

if(SCENEKB_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(SCENEKB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
