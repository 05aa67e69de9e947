semex_add_module(sim
  SOURCES ray_grid.cpp laser.cpp odometry_model.cpp controller.cpp camera.cpp sim_robot.cpp visiting_route.cpp
  DEPS semex::world semex::robot
  PRIVATE_DEPS opencv_core opencv_imgproc)
