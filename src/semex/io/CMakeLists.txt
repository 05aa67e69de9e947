semex_add_module(io
  SOURCES image_io.cpp world_draw.cpp trajectory_io.cpp scan_io.cpp carmen.cpp gap_draw.cpp
  DEPS semex::base semex::world semex::robot semex::perception yaml-cpp
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs ZLIB::ZLIB)
