add_library(semex_warnings INTERFACE)
target_compile_options(semex_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local -Wno-psabi
  # GCC 12 reports Eigen fixed-size temporaries as maybe-uninitialized (false positives).
  -Wno-maybe-uninitialized)
if(SEMEX_WERROR)
  target_compile_options(semex_warnings INTERFACE -Werror)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(semex_warnings INTERFACE -Wno-unknown-warning-option)
endif()
if(SEMEX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEMEX_FUZZ needs clang (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++ -DSEMEX_FUZZ=ON ...")
  endif()
  # Every library instrumented for coverage, ASan and UBSan (UB aborts, so the fuzzer sees it);
  # only the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SEMEX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# semex_add_module(NAME SOURCES ... DEPS ...): one library target per module folder.
# Installed and exported as semex::NAME (cmake/SemexInstall.cmake).
function(semex_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(semex_${name} ${ARG_SOURCES})
  add_library(semex::${name} ALIAS semex_${name})
  set_target_properties(semex_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(semex_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(semex_${name} PUBLIC ${ARG_DEPS} PRIVATE $<BUILD_INTERFACE:semex_warnings> ${ARG_PRIVATE_DEPS})
  set_property(GLOBAL APPEND PROPERTY SEMEX_MODULE_TARGETS semex_${name})
  # The Python extension (a shared object) links every module library.
  if(SEMEX_PYTHON)
    set_target_properties(semex_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endfunction()
