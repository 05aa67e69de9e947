semex_add_module(io
  SOURCES g2o.cpp image_io.cpp world_draw.cpp trajectory_io.cpp scan_io.cpp carmen.cpp gap_draw.cpp map_io.cpp map_draw.cpp ros_map.cpp svg_plot.cpp
  DEPS semex::base semex::world semex::robot semex::perception semex::map semex::slam yaml-cpp
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs ZLIB::ZLIB nlohmann_json::nlohmann_json)
