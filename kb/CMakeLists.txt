# scenekb::kb — the tabletop domain: geometry of oriented boxes and the camera's field of
# view, registered as built-ins for rule files; the observations and their JSON-lines
# stream; the WorldModel facade over a rule file. Depends on the engine, the rule language,
# Eigen and nlohmann/json (public, header-only: json_export.h); no PCL or OpenCV here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(scenekb_kb
  src/act.cpp
  src/builtins.cpp
  src/geometry.cpp
  src/json_export.cpp
  src/observation_stream.cpp
  src/observations.cpp
  src/preview.cpp
  src/state.cpp
  src/watches.cpp
  src/world_model.cpp
)
add_library(scenekb::kb ALIAS scenekb_kb)
target_include_directories(scenekb_kb PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(scenekb_kb PUBLIC scenekb::engine scenekb::rules Eigen3::Eigen
                      nlohmann_json::nlohmann_json PRIVATE scenekb_warnings)
target_compile_features(scenekb_kb PUBLIC cxx_std_20)  # as engine/CMakeLists.txt says
set_target_properties(scenekb_kb PROPERTIES OUTPUT_NAME scenekb_kb EXPORT_NAME kb)

# libFuzzer target (clang only, as rules/CMakeLists.txt says): the observation stream.
if(SCENEKB_BUILD_FUZZERS)
  add_executable(kb_stream_fuzzer fuzz/stream_fuzzer.cpp)
  target_compile_options(kb_stream_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(kb_stream_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(kb_stream_fuzzer PRIVATE scenekb::kb scenekb_warnings)
  target_compile_definitions(kb_stream_fuzzer PRIVATE
    SCENEKB_TABLETOP_RULES="${PROJECT_SOURCE_DIR}/rules/tabletop.yaml")
endif()

if(SCENEKB_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(SCENEKB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
