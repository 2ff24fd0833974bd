# What tests and studies score perception with, and nothing a robot runs: scores against
# ground-truth labels and boxes, the BOP dataset reader, and the relations between a frame's
# segments. Not installed.
add_library(scenekb_perception_eval STATIC
  bop.cpp
  detection_score.cpp
  label_score.cpp
  segment_relations.cpp
)
target_include_directories(scenekb_perception_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(scenekb_perception_eval PUBLIC scenekb::perception
                      PRIVATE nlohmann_json::nlohmann_json scenekb_warnings)
