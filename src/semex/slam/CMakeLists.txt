semex_add_module(slam SOURCES pose_graph.cpp scan_matcher.cpp map_pose_graph.cpp node_chain.cpp tr_loop_detector.cpp
  DEPS semex::geometry semex::base semex::robot semex::map semex::perception PRIVATE_DEPS semex_cholmod)
