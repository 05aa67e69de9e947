semex_add_module(map SOURCES hybrid_map.cpp occupancy_mapper.cpp scan_keyframes.cpp construct_cells.cpp construct_segmentation.cpp space_geometry.cpp construct_labels.cpp grid_openings.cpp
  DEPS semex::geometry semex::robot semex::grid semex::perception)
