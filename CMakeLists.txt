cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's PCL/VTK config needs FindMPI's C component (perception/).
project(scenekb VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCENEKB_BUILD_TESTS "Build the tests" ON)
option(SCENEKB_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SCENEKB_BUILD_EXAMPLES "Build the examples" ON)
option(SCENEKB_WERROR "Treat warnings as errors" OFF)
option(SCENEKB_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
set(SCENEKB_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(SCENEKB_TESTS_PER_BINARY
       "Register each test binary that trains a recognizer as one ctest test, not one per case"
       OFF)

add_library(scenekb_warnings INTERFACE)
target_compile_options(scenekb_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${SCENEKB_WERROR}>:-Werror>)
# GCC 12 reports -Wrestrict inside libstdc++ for `"literal" + std::string` at -O2 and above, a
# known false positive (GCC bug 105329); it says nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  target_compile_options(scenekb_warnings INTERFACE -Wno-restrict)
endif()
if(SCENEKB_SANITIZE)
  # _GLIBCXX_ASSERTIONS makes libstdc++ abort on what ASan cannot see inside an object: an
  # empty optional dereferenced, vector::operator[] past size() within its capacity. It does
  # not change the ABI, so PCL and OpenCV's prebuilt code mixes with it.
  add_compile_options(-fsanitize=${SCENEKB_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=${SCENEKB_SANITIZE})
endif()

# Fuzzing instruments every library for coverage, so libFuzzer can steer into the loader.
if(SCENEKB_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Boost 1.74 REQUIRED)

if(SCENEKB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # Each case of a gtest binary is a ctest test of its own, a process of its own: a binary
  # whose cases share a trained recognizer (a static, trained on first use) trains it once
  # per case. Under the sanitizers training takes about 4.5 s, so with
  # SCENEKB_TESTS_PER_BINARY those binaries run as one test each, their cases in one
  # process (and are not listed at build time, which under ASan is a process per binary).
  function(scenekb_add_gtest target)
    if(SCENEKB_TESTS_PER_BINARY)
      add_test(NAME ${target} COMMAND ${target})
    else()
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
    endif()
  endfunction()
endif()
if(SCENEKB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Where the tabletop rule file is installed: the package names it, and the installed command
# finds it from its own directory (cli/CMakeLists.txt).
include(GNUInstallDirs)
set(SCENEKB_INSTALL_RULES_DIR ${CMAKE_INSTALL_DATADIR}/scenekb/rules)

add_subdirectory(engine)
add_subdirectory(rules)
add_subdirectory(kb)
add_subdirectory(perception)
add_subdirectory(cli)
if(SCENEKB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SCENEKB_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# Installed CMake package: find_package(scenekb) gives scenekb::engine, scenekb::rules and
# scenekb::kb, and the `scenekb` command is installed to bin/. scenekb::perception is a
# component of its own (find_package(scenekb COMPONENTS perception)), in its own export set,
# so that a consumer of the reasoning core does not need PCL and OpenCV.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS scenekb_engine scenekb_rules scenekb_kb scenekb_warnings EXPORT scenekbTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS scenekb RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The rule file `scenekb perceive` uses when none is given (cli/perceive_command.h), and that
# the package names as scenekb_TABLETOP_RULES (SCENEKB_INSTALL_RULES_DIR, set above).
install(FILES rules/tabletop.yaml DESTINATION ${SCENEKB_INSTALL_RULES_DIR})
install(TARGETS scenekb_perception EXPORT scenekbPerceptionTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY engine/include/ rules/include/ kb/include/ perception/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT scenekbTargets NAMESPACE scenekb::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scenekb)
install(EXPORT scenekbPerceptionTargets NAMESPACE scenekb::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scenekb)
configure_package_config_file(cmake/scenekbConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/scenekbConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scenekb
  PATH_VARS SCENEKB_INSTALL_RULES_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/scenekbConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scenekbConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/scenekbConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scenekb)
