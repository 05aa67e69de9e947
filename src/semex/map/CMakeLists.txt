semex_add_module(map SOURCES hybrid_map.cpp DEPS semex::geometry)
