semex_add_module(localize SOURCES localizer.cpp
  DEPS semex::map semex::perception opencv_core
  PRIVATE_DEPS opencv_calib3d opencv_features2d TBB::tbb)
