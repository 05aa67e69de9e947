add_library(semex_base INTERFACE)
add_library(semex::base ALIAS semex_base)
target_include_directories(semex_base INTERFACE ${PROJECT_SOURCE_DIR}/src)
