semex_add_module(grid SOURCES grid_planning.cpp DEPS Eigen3::Eigen PRIVATE_DEPS opencv_core opencv_imgproc)
