# The fuzzing targets (every reader of outside input) as a library: the libFuzzer harnesses
# below use it (SEMEX_FUZZ, clang only) and so does the corpus replay test of every build
# (tests/fuzz/corpus_replay_test.cpp).
set(SEMEX_FUZZ_TARGETS world_yaml ros_map_yaml map_image houseexpo carmen g2o map_json model_file config_yaml)
add_library(semex_fuzz_targets STATIC targets.cpp)
target_include_directories(semex_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(semex_fuzz_targets PUBLIC semex::world semex::io semex::slam semex::perception semex_app_checks
                      PRIVATE ZLIB::ZLIB semex_warnings)

if(SEMEX_FUZZ)
  foreach(t ${SEMEX_FUZZ_TARGETS})
    add_executable(${t}_fuzzer ${t}_fuzzer.cpp)
    target_link_libraries(${t}_fuzzer PRIVATE semex_fuzz_targets)
    target_link_options(${t}_fuzzer PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
