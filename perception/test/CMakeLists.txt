# Real-data tests find ../shared/data (or $SCENEKB_DATA) at run time and skip when it is absent.
set(SCENEKB_PERCEPTION_TESTS annotation_test bop_test hidden_bottoms_test episode_score_test convex_outline_test cv_images_test detection_score_test
    distinct_templates_test hull_candidates_test linemod_region_test linemod_test mesh_test model_file_test pcd_test scenario_test perception_test pose_refinement_test
    segment_classifier_test segmentation_test synthetic_camera_test tiling_consensus_test convex_grouping_test mosd_relations_test
    mosd_segmentation_test)
foreach(test ${SCENEKB_PERCEPTION_TESTS})
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE scenekb::perception scenekb_perception_eval scenekb_warnings GTest::gtest
                        GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json)
  target_compile_definitions(${test} PRIVATE
    SCENEKB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
  scenekb_add_gtest(${test})
endforeach()
# These test internal pieces of perception, whose headers are not public.
foreach(test convex_grouping_test convex_outline_test cv_images_test distinct_templates_test
             hull_candidates_test linemod_region_test tiling_consensus_test)
  target_include_directories(${test} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
endforeach()
# cv_images.h and distinct_templates.h speak OpenCV; the hull filter is checked against
# OpenCV's minAreaRect; linemod_test reads a saved template file as OpenCV does.
foreach(test cv_images_test distinct_templates_test hull_candidates_test linemod_test)
  target_include_directories(${test} PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(${test} PRIVATE opencv_core opencv_imgproc)
endforeach()
