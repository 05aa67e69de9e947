semex_add_module(slam SOURCES pose_graph.cpp DEPS semex::geometry semex::base PRIVATE_DEPS semex_cholmod)
