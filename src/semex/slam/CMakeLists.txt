semex_add_module(slam SOURCES pose_graph.cpp scan_matcher.cpp DEPS semex::geometry semex::base semex::robot PRIVATE_DEPS semex_cholmod)
