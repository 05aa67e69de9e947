cmake_minimum_required(VERSION 3.25)
project(semex VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEMEX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SEMEX_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Warnings are errors in CI (the CI environment sets CI) or when SEMEX_WERROR is set.
set(SEMEX_WERROR_DEFAULT OFF)
if(DEFINED ENV{CI} OR DEFINED ENV{SEMEX_WERROR})
  set(SEMEX_WERROR_DEFAULT ON)
endif()
option(SEMEX_WERROR "Treat warnings as errors" ${SEMEX_WERROR_DEFAULT})
option(SEMEX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEMEX_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only; scripts/fuzz.sh runs them)" OFF)
# The Python module (python/, docs/python.md): on when pybind11 and the Python headers are
# found, quietly off otherwise. Its libraries are then built position-independent.
# Debian's interpreter first (its python3-* packages are the dependencies); another one with
# -DPython3_EXECUTABLE=... The sanitizer build leaves the module out: an instrumented
# extension would need the sanitizer runtime preloaded into python3.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND AND NOT SEMEX_SANITIZE)
  find_package(pybind11 CONFIG QUIET)
endif()
set(SEMEX_PYTHON_DEFAULT OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(SEMEX_PYTHON_DEFAULT ON)
endif()
option(SEMEX_PYTHON "Build the Python module semex (needs pybind11 and the Python headers)" ${SEMEX_PYTHON_DEFAULT})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "semex: no CMAKE_BUILD_TYPE given, using Release")
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_program(SEMEX_CCACHE ccache)
if(SEMEX_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SEMEX_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(SemexDependencies)
include(SemexWarnings)

add_subdirectory(src/semex)
add_subdirectory(apps/semex)
add_subdirectory(fuzz)
if(SEMEX_PYTHON)
  add_subdirectory(python)
endif()
include(SemexInstall)

if(SEMEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SEMEX_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
