# The Python module `semex` (docs/python.md): the pure-Python package python/semex/ and the
# compiled extension semex._semex, assembled in <build>/python/semex/ so that
# PYTHONPATH=<build>/python finds it, and installed where the system's python3 looks.
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "SEMEX_PYTHON=ON needs the Python headers and pybind11 (Debian: python3-dev python3-pybind11)")
endif()

pybind11_add_module(semex_python MODULE
  bindings/module.cpp bindings/convert.cpp bindings/world_bindings.cpp bindings/map_bindings.cpp
  bindings/slam_bindings.cpp bindings/perception_bindings.cpp bindings/explore_bindings.cpp)
set(SEMEX_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/semex)
set_target_properties(semex_python PROPERTIES OUTPUT_NAME _semex LIBRARY_OUTPUT_DIRECTORY ${SEMEX_PYTHON_PACKAGE_DIR})
target_include_directories(semex_python PRIVATE ${PROJECT_SOURCE_DIR})
# semex_app_checks: the settings checks the CLI runs, so a config is refused alike here.
set_target_properties(semex_app_checks semex_app_summary PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(semex_python PRIVATE semex_app_checks semex_app_summary semex::world semex::sim semex::io semex::eval semex::slam
                      semex::explore semex::localize semex::perception TBB::tbb nlohmann_json::nlohmann_json semex_warnings)

# The pure-Python files beside the extension (copied at every build, so edits show up).
set(SEMEX_PYTHON_FILES __init__.py __init__.pyi py.typed)
foreach(f ${SEMEX_PYTHON_FILES})
  add_custom_command(TARGET semex_python POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/semex/${f} ${SEMEX_PYTHON_PACKAGE_DIR}/${f}
                     VERBATIM)
endforeach()

# Where `cmake --install` puts the package, decided at install time from the prefix given
# then (`--prefix`): /usr -> lib/python3/dist-packages (Debian's own), ~/.local ->
# lib/python3.X/site-packages (the user site), any other prefix -> lib/python3.X/dist-packages
# (/usr/local's, on Debian's path). SEMEX_PYTHON_INSTALL_DIR overrides it.
set(SEMEX_PYTHON_INSTALL_DIR "" CACHE STRING "install folder of the Python package (relative to the prefix, or absolute); empty: by the prefix")
set(semex_python_version "python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}")
install(CODE "
  set(SEMEX_PYTHON_DEST \"${SEMEX_PYTHON_INSTALL_DIR}\")
  if(SEMEX_PYTHON_DEST STREQUAL \"\")
    if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
      set(SEMEX_PYTHON_DEST lib/python3/dist-packages)
    elseif(CMAKE_INSTALL_PREFIX STREQUAL \"\$ENV{HOME}/.local\")
      set(SEMEX_PYTHON_DEST lib/${semex_python_version}/site-packages)
    else()
      set(SEMEX_PYTHON_DEST lib/${semex_python_version}/dist-packages)
    endif()
  endif()
  if(NOT IS_ABSOLUTE \"\${SEMEX_PYTHON_DEST}\")
    set(SEMEX_PYTHON_DEST \"\${CMAKE_INSTALL_PREFIX}/\${SEMEX_PYTHON_DEST}\")
  endif()
  file(INSTALL DESTINATION \"\${SEMEX_PYTHON_DEST}/semex\" TYPE FILES FILES
       \"$<TARGET_FILE:semex_python>\" \"${CMAKE_CURRENT_SOURCE_DIR}/semex/__init__.py\"
       \"${CMAKE_CURRENT_SOURCE_DIR}/semex/__init__.pyi\" \"${CMAKE_CURRENT_SOURCE_DIR}/semex/py.typed\")
")
