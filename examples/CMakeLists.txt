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

# The closed loop: perception -> KB -> clingo -> actions in the world -> watches -> replan.
if(TARGET scenekb::perception)
  add_executable(closed_loop closed_loop.cpp)
  target_link_libraries(closed_loop PRIVATE scenekb::kb scenekb::perception scenekb_warnings)
  target_include_directories(closed_loop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(closed_loop PRIVATE SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The structure is built in the KB and in the world, after the intervention and a replan.
  add_test(NAME Examples.ClosedLoopBuildsTheTowerAndReplansAfterTheIntervention COMMAND closed_loop)
  set_tests_properties(
    Examples.ClosedLoopBuildsTheTowerAndReplansAfterTheIntervention
    PROPERTIES PASS_REGULAR_EXPRESSION
               "intervention: green knocked off.*the watch fired: .*replan \\(clingo.*structure built: yes in the KB, yes in the world; replans: [1-9]; intervention: yes")
endif()
