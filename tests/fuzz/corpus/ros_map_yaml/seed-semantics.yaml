image: m.pgm
resolution: 0.1
origin: [-1.0, 2.0, 0.5]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
semantics:
  regions_image: r.pgm
  regions:
    - {id: 1, label: lab, name: Lab-1}
    - {id: 2, label: corridor, name: Corridor}
