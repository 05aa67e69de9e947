semex_add_module(map SOURCES hybrid_map.cpp occupancy_mapper.cpp map_pose_graph.cpp
  DEPS semex::geometry semex::robot semex::world semex::slam)
