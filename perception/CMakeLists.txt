# scenekb::perception — images and clouds to observations: readers for PCD files, depth
# segmentation of a tabletop (PCL), and (later) the synthetic camera and LINE-MOD (OpenCV).
# PCL and OpenCV are private: their headers stay in src/, and the public headers need only
# Eigen and kb/observations.h.
#
# Debian's PCL config loads VTK's, which needs FindMPI's C component: find it first.
find_package(MPI COMPONENTS C)
find_package(PCL 1.12 REQUIRED COMPONENTS common io filters sample_consensus search kdtree
             segmentation)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs rgbd)

add_library(scenekb_perception
  src/clusters.cpp
  src/cv_images.cpp
  src/frame_relations.cpp
  src/images.cpp
  src/label_score.cpp
  src/linemod.cpp
  src/mesh.cpp
  src/ply.cpp
  src/rasterizer.cpp
  src/synthetic_camera.cpp
  src/pcd.cpp
  src/pcl_cloud.cpp
  src/rgbd_frame.cpp
  src/segment_box.cpp
  src/segmentation.cpp
  src/table_plane.cpp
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
                      scenekb_warnings)
set_target_properties(scenekb_perception PROPERTIES OUTPUT_NAME scenekb_perception
                      EXPORT_NAME perception)

if(SCENEKB_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(SCENEKB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
