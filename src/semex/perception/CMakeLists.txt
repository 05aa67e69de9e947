semex_add_module(perception SOURCES gaps.cpp DEPS semex::robot)
