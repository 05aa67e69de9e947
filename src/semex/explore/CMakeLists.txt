semex_add_module(explore SOURCES explorer.cpp frontier_explorer.cpp
  DEPS semex::robot semex::perception semex::map semex::world semex::slam
  PRIVATE_DEPS opencv_core)
