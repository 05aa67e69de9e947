# The settings checks every command runs first (also used by the fuzzing targets).
add_library(semex_app_checks STATIC config_check.cpp)
target_include_directories(semex_app_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(semex_app_checks PUBLIC semex::sim semex::slam semex::explore semex::localize semex::map PRIVATE semex_warnings)
# summary.json's composition, shared by the CLI and the Python module.
add_library(semex_app_summary STATIC run_summary.cpp)
target_include_directories(semex_app_summary PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(semex_app_summary PUBLIC semex::sim semex::slam semex::explore semex::eval semex::map nlohmann_json::nlohmann_json PRIVATE semex_warnings)
add_executable(semex main.cpp cli_util.cpp run_folder.cpp world_commands.cpp sim_commands.cpp gaps_command.cpp classifier_commands.cpp relax_command.cpp explore_command.cpp localize_commands.cpp similarity_command.cpp bench_command.cpp bench_runs.cpp bench_report.cpp label_commands.cpp view_command.cpp segmentation_commands.cpp)
target_include_directories(semex PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(semex PRIVATE semex_app_checks semex_app_summary semex::world semex::sim semex::io semex::eval semex::slam semex::explore semex::localize TBB::tbb CLI11::CLI11 nlohmann_json::nlohmann_json semex_warnings)
