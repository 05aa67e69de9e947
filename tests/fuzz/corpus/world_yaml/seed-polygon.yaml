semex_world: 1
name: poly
regions:
  - {id: 1, label: lab, polygon: [[0, 0], [4, 0], [4, 3], [2, 5], [0, 3]]}
  - {id: 2, label: corridor, rect: [4, 0, 10, 2]}
doors:
  - {name: D1, from: [4, 0.5], to: [4, 1.5]}
walls:
  - [[6, 0], [6, 1]]
furniture:
  - {kind: desk, center: [1, 1], size: [1, 0.5], yaw: 0.3, height: 0.75}
