semex_add_module(localize SOURCES localizer.cpp camera_geometry.cpp planar_pnp.cpp point_map.cpp
  DEPS semex::map semex::perception opencv_core
  PRIVATE_DEPS opencv_calib3d opencv_features2d TBB::tbb)
