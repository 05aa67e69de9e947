add_library(semex_warnings INTERFACE)
target_compile_options(semex_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local -Wno-psabi
  # GCC 12 reports Eigen fixed-size temporaries as maybe-uninitialized (false positives).
  -Wno-maybe-uninitialized)
if(SEMEX_WERROR)
  target_compile_options(semex_warnings INTERFACE -Werror)
endif()
if(SEMEX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# semex_add_module(NAME SOURCES ... DEPS ...): one library target per module folder.
function(semex_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(semex_${name} ${ARG_SOURCES})
  add_library(semex::${name} ALIAS semex_${name})
  target_include_directories(semex_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(semex_${name} PUBLIC ${ARG_DEPS} PRIVATE semex_warnings ${ARG_PRIVATE_DEPS})
endfunction()
