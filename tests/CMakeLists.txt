# Cross-component tests.

add_subdirectory(rules)
add_subdirectory(hostile)

# The installed package works from a separate CMake project: install to a scratch prefix, then
# configure, build and run tests/install/consumer (the reasoning core) and
# tests/install/perception_consumer (the perception component) against it. (Not in sanitizer builds: the
# consumer would need the sanitizer runtime on its link line.)
if(NOT SCENEKB_SANITIZE)
  add_test(NAME InstalledPackageIsUsableWithFindPackage
           COMMAND ${CMAKE_COMMAND}
                   -DSCENEKB_BUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSCENEKB_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/install-check
                   -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                   -DPERCEPTION_CONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/perception_consumer
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check.cmake)
endif()
