# Run by ctest: installs the build to a scratch prefix and builds a consumer project with it.
file(REMOVE_RECURSE "${SCENEKB_SCRATCH}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${SCENEKB_BUILD_DIR}"
                        --prefix "${SCENEKB_SCRATCH}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${SCENEKB_SCRATCH}/consumer"
                        "-DCMAKE_PREFIX_PATH=${SCENEKB_SCRATCH}/prefix"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${SCENEKB_SCRATCH}/consumer" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed")
endif()
execute_process(COMMAND "${SCENEKB_SCRATCH}/consumer/consumer" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "covered\\(b1\\)" OR NOT out MATCHES "known\\(b7\\)"
   OR NOT out MATCHES "onTable\\(obj1\\)")
  message(FATAL_ERROR "the consumer (C++17 by default) did not derive covered(b1), known(b7) "
                      "and, with the installed rule file, onTable(obj1): ${out}")
endif()
# The perception component, from a project that enables C as its config asks.
execute_process(COMMAND ${CMAKE_COMMAND} -S "${PERCEPTION_CONSUMER_DIR}"
                        -B "${SCENEKB_SCRATCH}/perception_consumer"
                        "-DCMAKE_PREFIX_PATH=${SCENEKB_SCRATCH}/prefix"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the perception consumer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${SCENEKB_SCRATCH}/perception_consumer"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the perception consumer failed")
endif()
execute_process(COMMAND "${SCENEKB_SCRATCH}/perception_consumer/perception_consumer"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "segments 1")
  message(FATAL_ERROR "the perception consumer did not segment its cube: ${out}")
endif()
if(NOT EXISTS "${SCENEKB_SCRATCH}/prefix/bin/scenekb")
  message(FATAL_ERROR "the scenekb command was not installed")
endif()
# The installed command finds its rule file beside itself, wherever the prefix is: moved to
# another prefix and run elsewhere than the source tree, perceive gets as far as the frame
# (the rules are read first).
file(REMOVE_RECURSE "${SCENEKB_SCRATCH}/moved")
file(COPY "${SCENEKB_SCRATCH}/prefix/" DESTINATION "${SCENEKB_SCRATCH}/moved")
execute_process(COMMAND "${SCENEKB_SCRATCH}/moved/bin/scenekb" perceive no-such-frame.pcd
                WORKING_DIRECTORY "${SCENEKB_SCRATCH}"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "no-such-frame.pcd" OR err MATCHES "no rule file")
  message(FATAL_ERROR "the moved scenekb did not find its installed rule file: ${err}")
endif()
