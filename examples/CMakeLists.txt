add_executable(tower_cascade tower_cascade.cpp)
target_link_libraries(tower_cascade PRIVATE scenekb::engine scenekb_warnings)
target_include_directories(tower_cascade PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(planner_episode planner_episode.cpp)
target_link_libraries(planner_episode PRIVATE scenekb::kb scenekb_warnings)
target_compile_definitions(planner_episode
                           PRIVATE SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
# The example does what it says: the blue cube put back is obj2 again, by the remembered
# alternative of the identity update.
add_test(NAME Examples.PlannerEpisodeGivesTheReturningCubeItsOldId COMMAND planner_episode)
set_tests_properties(
  Examples.PlannerEpisodeGivesTheReturningCubeItsOldId
  PROPERTIES PASS_REGULAR_EXPRESSION
             "put back beside\n.*obj2: blue cube, confidence 60, in the scene\n.*in_scene\\(obj2\\)  \\[premise from update recognised, else 1")
