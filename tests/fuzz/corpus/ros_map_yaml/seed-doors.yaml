image: m.pgm
resolution: 0.1
origin: [0, 0, 0]
mode: scale
semantics:
  regions_image: r.pgm
  regions:
    - {id: 1, label: lab}
    - {id: 2, label: lab}
  doors:
    - [[2.0, 0.8], [2.0, 1.2]]
