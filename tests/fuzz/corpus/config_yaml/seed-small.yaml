sim:
  laser: {beams: 181, range_max_m: 8}
  camera: {width: 160, height: 120, views: 3, localization_views: 3}
explore:
  max_nodes: 100
  policy: "v2"
limits:
  max_grid_cells: 1e6
