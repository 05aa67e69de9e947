semex_add_module(robot SOURCES robot.cpp DEPS semex::geometry semex::base)
