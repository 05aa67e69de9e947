semex_add_module(geometry SOURCES segment2.cpp gaussian.cpp tour.cpp DEPS Eigen3::Eigen)
