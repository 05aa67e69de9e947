semex_add_module(map SOURCES hybrid_map.cpp occupancy_mapper.cpp
  DEPS semex::geometry semex::robot semex::world)
