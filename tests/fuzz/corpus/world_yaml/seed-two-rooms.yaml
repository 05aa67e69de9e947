# A lab and a corridor joined by one door: the smallest world, for quick tests.
semex_world: 1
name: two-rooms
resolution: 0.05
wall_thickness: 0.15
margin: 0.5
regions:
  - {id: 1, label: lab, name: Lab-1, rect: [0, 0, 6, 5]}
  - {id: 2, label: corridor, name: Corridor, rect: [-1, -2.2, 12, 0]}
doors:
  - {name: TR1, from: [2.5, 0], to: [3.5, 0]}
furniture:
  - {kind: shelf, center: [5.7, 2.5], size: [1.8, 0.4], yaw: 1.5707963, height: 1.9}
  - {kind: desk, center: [1.5, 4.5], size: [1.6, 0.8], yaw: 0, height: 0.75}
  - {kind: desk, center: [4.2, 4.5], size: [1.6, 0.8], yaw: 0, height: 0.75}
appearance:
  seed: 5
