# Built-in worlds: data/worlds/*.yaml compiled into the library.
file(GLOB SEMEX_WORLD_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/worlds/*.yaml)
string(REPLACE ";" "|" SEMEX_WORLD_FILES_ARG "${SEMEX_WORLD_FILES}")
set(SEMEX_BUILTIN_CPP ${CMAKE_CURRENT_BINARY_DIR}/builtin_worlds_data.cpp)
add_custom_command(
  OUTPUT ${SEMEX_BUILTIN_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SEMEX_BUILTIN_CPP} "-DFILES=${SEMEX_WORLD_FILES_ARG}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedWorlds.cmake
  DEPENDS ${SEMEX_WORLD_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedWorlds.cmake
  COMMENT "Embedding built-in worlds"
  VERBATIM)

semex_add_module(world
  SOURCES world.cpp world_spec.cpp semantics.cpp raster_maps.cpp houseexpo.cpp load.cpp
          generator.cpp ${SEMEX_BUILTIN_CPP}
  DEPS semex::base semex::geometry semex::grid
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json)
