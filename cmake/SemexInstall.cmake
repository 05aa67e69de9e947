# `cmake --install build [--prefix P]`: the semex command, the module libraries and their
# headers, and a CMake package, so that another project can
#   find_package(semex REQUIRED)
#   target_link_libraries(app PRIVATE semex::explore semex::sim)
# (tests/install/ builds and runs such a project against an installed semex).
include(CMakePackageConfigHelpers)

get_property(semex_modules GLOBAL PROPERTY SEMEX_MODULE_TARGETS)
# libsvm and CHOLMOD have no CMake config on Debian: their interface targets travel with the
# package (absolute paths of this system's libraries, as find_library found them).
set_target_properties(semex_libsvm PROPERTIES EXPORT_NAME libsvm)
set_target_properties(semex_cholmod PROPERTIES EXPORT_NAME cholmod)
install(TARGETS ${semex_modules} semex_libsvm semex_cholmod EXPORT semexTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS semex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Public headers only: explore/internal/ is the explore module's own.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/semex DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "internal" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/configs DESTINATION ${CMAKE_INSTALL_DATADIR}/semex)

set(semex_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/semex)
install(EXPORT semexTargets NAMESPACE semex:: DESTINATION ${semex_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/semexConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/semexConfig.cmake INSTALL_DESTINATION ${semex_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/semexConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/semexConfig.cmake ${PROJECT_BINARY_DIR}/semexConfigVersion.cmake
        DESTINATION ${semex_cmake_dir})
