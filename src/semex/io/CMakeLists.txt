# The map viewer's page (viewer/: skeleton, style, script) compiled into the library.
set(SEMEX_VIEWER_FILES ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.css
                       ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js)
string(REPLACE ";" "|" SEMEX_VIEWER_FILES_ARG "${SEMEX_VIEWER_FILES}")
set(SEMEX_VIEWER_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets_data.cpp)
add_custom_command(
  OUTPUT ${SEMEX_VIEWER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SEMEX_VIEWER_CPP} "-DFILES=${SEMEX_VIEWER_FILES_ARG}" "-DSYMBOLS=kHtml|kStyle|kScript"
          -DHEADER=semex/io/internal/viewer_assets.hpp -DNAMESPACE=semex::io::viewer -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${SEMEX_VIEWER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the map viewer's page"
  VERBATIM)

semex_add_module(io
  SOURCES g2o.cpp image_io.cpp world_draw.cpp trajectory_io.cpp scan_io.cpp carmen.cpp gap_draw.cpp map_io.cpp map_draw.cpp ros_map.cpp svg_plot.cpp
          map_viewer.cpp label_image.cpp ${SEMEX_VIEWER_CPP}
  DEPS semex::base semex::world semex::robot semex::perception semex::map semex::slam yaml-cpp
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs ZLIB::ZLIB nlohmann_json::nlohmann_json)
