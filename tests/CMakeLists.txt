find_package(GTest REQUIRED)
include(GoogleTest)

# semex_add_test(NAME SOURCES... DEPS... [PROPERTIES...]): one executable per module folder.
function(semex_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main semex_warnings)
  target_compile_definitions(${name} PRIVATE
    SEMEX_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    SEMEX_BINARY="$<TARGET_FILE:semex>"
    SEMEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ${ARG_PROPERTIES})
endfunction()

semex_add_test(base_tests SOURCES base/text_file_test.cpp DEPS semex::base)
semex_add_test(geometry_tests
  SOURCES geometry/pose2_test.cpp geometry/segment2_test.cpp geometry/gaussian_test.cpp geometry/random_test.cpp geometry/tour_test.cpp
  DEPS semex::geometry)
semex_add_test(grid_tests SOURCES grid/grid_planning_test.cpp DEPS semex::grid)
semex_add_test(world_tests
  SOURCES world/world_spec_test.cpp world/ros_map_test.cpp world/houseexpo_test.cpp world/generator_test.cpp
          world/shared_data_test.cpp world/builtin_worlds_test.cpp
  DEPS semex::world opencv_core opencv_imgcodecs)
semex_add_test(sim_tests
  SOURCES sim/ray_grid_test.cpp sim/laser_test.cpp sim/odometry_model_test.cpp sim/controller_test.cpp
          sim/sim_robot_test.cpp sim/camera_test.cpp
  DEPS semex::sim opencv_core opencv_imgproc opencv_features2d)
semex_add_test(perception_tests
  SOURCES perception/gaps_test.cpp perception/descriptor_distances_test.cpp perception/image_matching_test.cpp perception/image_index_test.cpp perception/vocabulary_tree_test.cpp perception/histogram_kernels_test.cpp perception/construct_label_test.cpp
  DEPS semex::perception semex::sim)
semex_add_test(eval_tests SOURCES eval/gap_eval_test.cpp perception/place_classifier_test.cpp eval/exploration_bound_test.cpp eval/loop_baselines_test.cpp eval/similarity_eval_test.cpp eval/exploration_eval_test.cpp eval/segmentation_eval_test.cpp eval/construct_eval_test.cpp DEPS semex::eval)
semex_add_test(map_tests SOURCES map/hybrid_map_test.cpp map/occupancy_mapper_test.cpp map/space_geometry_test.cpp map/construct_labels_test.cpp map/grid_openings_test.cpp
          map/scan_keyframes_test.cpp map/construct_cells_test.cpp map/construct_segmentation_test.cpp DEPS semex::map semex::io semex::sim)
semex_add_test(explore_tests SOURCES explore/explorer_test.cpp explore/frontier_explorer_test.cpp explore/view_check_test.cpp explore/v2_work_test.cpp explore/gap_book_test.cpp DEPS semex::explore semex::eval semex::io)
semex_add_test(explore_label_tests SOURCES explore/construct_labels_test.cpp explore/return_to_start_test.cpp DEPS semex::explore semex::eval)
semex_add_test(slam_tests SOURCES slam/pose_graph_test.cpp slam/scan_matcher_test.cpp slam/map_pose_graph_test.cpp slam/node_chain_test.cpp
          slam/tr_loop_detector_test.cpp DEPS semex::slam semex::sim semex::io)
semex_add_test(io_tests
  SOURCES io/trajectory_io_test.cpp io/scan_io_test.cpp io/config_yaml_test.cpp io/files_test.cpp io/world_draw_test.cpp io/carmen_test.cpp io/g2o_test.cpp
          io/ros_map_test.cpp io/map_draw_test.cpp io/svg_plot_test.cpp io/map_viewer_test.cpp io/label_image_test.cpp
  DEPS semex::io semex::sim semex::perception ZLIB::ZLIB nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
# The CLI's commands use the default place model, trained into the user's cache on first use.
# On a cold cache every test process would train it at once (and time out): one setup test
# trains it first, the CLI tests wait for it.
add_test(NAME DefaultModel.TrainedIntoTheCache COMMAND $<TARGET_FILE:semex> train --default)
set_tests_properties(DefaultModel.TrainedIntoTheCache PROPERTIES FIXTURES_SETUP default_model TIMEOUT 1500)
semex_add_test(cli_tests SOURCES apps/cli_test.cpp apps/bench_sweep_test.cpp DEPS semex::world semex::io nlohmann_json::nlohmann_json
  PROPERTIES FIXTURES_REQUIRED default_model)
add_dependencies(cli_tests semex)
semex_add_test(localize_tests SOURCES localize/localizer_test.cpp localize/camera_geometry_test.cpp localize/planar_pnp_test.cpp
          localize/point_map_test.cpp DEPS semex::localize semex::sim opencv_calib3d)

# semex bench's report page in headless Chromium (skipped, exit 77, without Chromium/playwright).
add_test(NAME cli.ReportInChromium COMMAND ${PROJECT_SOURCE_DIR}/tests/apps/report_in_chromium.sh $<TARGET_FILE:semex>)
set_tests_properties(cli.ReportInChromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_REQUIRED default_model)
# semex view's page in headless Chromium (skipped, exit 77, without Chromium/playwright); the
# screenshot is left in the build folder for a person to look at.
add_test(NAME cli.ViewerInChromium COMMAND ${PROJECT_SOURCE_DIR}/tests/apps/viewer_in_chromium.sh $<TARGET_FILE:semex>
                                          ${PROJECT_BINARY_DIR}/viewer_two_rooms.png)
set_tests_properties(cli.ViewerInChromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_REQUIRED default_model)

# `cmake --install` of this build tree, then a project outside it that finds semex with
# find_package(semex) and links four modules (tests/install/consumer).
add_test(NAME install.AProjectFindsAndLinksTheInstalledPackage
         COMMAND ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/install_test)
set_tests_properties(install.AProjectFindsAndLinksTheInstalledPackage PROPERTIES TIMEOUT 300)

# The fuzzing corpus (seeds and every crash found, fixed) replayed through the fuzzing
# targets by the normal build (fuzz/, scripts/fuzz.sh).
semex_add_test(fuzz_corpus_tests SOURCES fuzz/corpus_replay_test.cpp DEPS semex_fuzz_targets)

# Faulty inputs through the binary (each exit 2 or 3, under a 2 GB address-space limit) and the
# run folder killed at many moments of a rerun (tests/apps/reliability_test.cpp, run_folder_test.cpp).
semex_add_test(reliability_tests SOURCES apps/reliability_test.cpp apps/run_folder_test.cpp DEPS semex::geometry nlohmann_json::nlohmann_json
  PROPERTIES FIXTURES_REQUIRED default_model)
add_dependencies(reliability_tests semex)

# Faults injected into the simulator, each explored through (sim::FaultConfig).
semex_add_test(sim_fault_tests SOURCES sim/sim_faults_test.cpp DEPS semex::explore semex::eval semex::sim
  PROPERTIES FIXTURES_REQUIRED default_model)

# The Python module's pytest suite (tests/python/, docs/python.md), with the module of this
# build first on the path. Skipped (exit 77, said in the output) when the module is not built
# or the interpreter lacks pytest or numpy.
set(semex_pytest_ready OFF)
if(SEMEX_PYTHON)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE semex_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(semex_pytest_missing EQUAL 0)
    set(semex_pytest_ready ON)
  endif()
endif()
if(semex_pytest_ready)
  add_test(NAME python.pytest COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;SEMEX_BINARY=$<TARGET_FILE:semex>")
else()
  add_test(NAME python.pytest COMMAND sh -c "echo 'skipped: the Python module is not built (SEMEX_PYTHON off) or ${Python3_EXECUTABLE} has no pytest and numpy'; exit 77")
  set_tests_properties(python.pytest PROPERTIES SKIP_RETURN_CODE 77)
endif()

# semex segment and eval-segmentation through the binary (no place model needed).
semex_add_test(segmentation_cli_tests SOURCES apps/segmentation_cli_test.cpp
  DEPS semex::world semex::io nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
add_dependencies(segmentation_cli_tests semex)
