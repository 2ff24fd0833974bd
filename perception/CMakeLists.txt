# scenekb::perception — images and clouds to observations: readers (PCD, image pairs, PLY,
# model files), depth segmentation of a tabletop (PCL), the synthetic camera, LINE-MOD and
# LINE-MOD&HS (OpenCV), pose refinement, the sources (segmentation, LINE-MOD) and the runner
# that schedules them. What only evaluation needs (scores, the BOP reader) is in eval/.
# PCL and OpenCV are private: their headers stay in src/, and the public headers need only
# Eigen and the headers of kb/ (observations), rules/ (diagnostics) and engine/ (options).
#
# Debian's PCL config loads VTK's, which needs FindMPI's C component: find it first.
find_package(MPI COMPONENTS C)
find_package(PCL 1.12 REQUIRED COMPONENTS common io filters sample_consensus search kdtree
             registration segmentation)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs rgbd)
find_package(ZLIB REQUIRED)  # to check gzipped template files as OpenCV will read them

add_library(scenekb_perception
  src/clusters.cpp
  src/convex_grouping.cpp
  src/convex_outline.cpp
  src/cv_images.cpp
  src/distinct_templates.cpp
  src/episode.cpp
  src/episode_score.cpp
  src/image_header.cpp
  src/images.cpp
  src/frame_context.cpp
  src/hidden_bottoms.cpp
  src/hidden_middles.cpp
  src/linemod.cpp
  src/linemod_source.cpp
  src/linemod_region.cpp
  src/mesh.cpp
  src/model_file.cpp
  src/yaml_file_reader.cpp
  src/ply.cpp
  src/ply_header.cpp
  src/rasterizer.cpp
  src/synthetic_camera.cpp
  src/pcd.cpp
  src/plot.cpp
  src/pcd_header.cpp
  src/perception.cpp
  src/pose_refinement.cpp
  src/pcl_cloud.cpp
  src/tiling_consensus.cpp
  src/visibility.cpp
  src/rgbd_frame.cpp
  src/scenario.cpp
  src/scenario_state.cpp
  src/segment_box.cpp
  src/segment_classifier.cpp
  src/settle_hues.cpp
  src/segmentation.cpp
  src/segmentation_source.cpp
  src/table_plane.cpp
  src/template_checks.cpp
)
add_library(scenekb::perception ALIAS scenekb_perception)
target_include_directories(scenekb_perception PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# PCL's headers are system headers here: their own warnings are not ours to fix.
target_include_directories(scenekb_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(scenekb_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(scenekb_perception PUBLIC scenekb::kb
                      PRIVATE ${PCL_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs opencv_rgbd
                      ZLIB::ZLIB nlohmann_json::nlohmann_json yaml-cpp scenekb_warnings)
target_compile_features(scenekb_perception PUBLIC cxx_std_20)  # as engine/CMakeLists.txt says
set_target_properties(scenekb_perception PROPERTIES OUTPUT_NAME scenekb_perception
                      EXPORT_NAME perception)

# libFuzzer target (clang only, as rules/CMakeLists.txt says): the input files.
if(SCENEKB_BUILD_FUZZERS)
  add_executable(perception_input_files_fuzzer fuzz/input_files_fuzzer.cpp)
  target_compile_options(perception_input_files_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(perception_input_files_fuzzer PRIVATE -fsanitize=fuzzer)
  target_include_directories(perception_input_files_fuzzer PRIVATE
                             ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(perception_input_files_fuzzer PRIVATE scenekb::perception
                        scenekb_warnings)
endif()

if(SCENEKB_BUILD_TESTS OR SCENEKB_BUILD_BENCHMARKS)
  add_subdirectory(eval)
endif()
if(SCENEKB_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(SCENEKB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
