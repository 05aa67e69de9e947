# A small flat: a hall with a kitchen, a living room, two bedrooms and a bathroom.
# Labels outside the lab/corridor pair, and a loop hall -> kitchen -> living room -> hall.
semex_world: 1
name: small-house
resolution: 0.05
wall_thickness: 0.15
margin: 0.5
regions:
  - {id: 1, label: hall, name: Hall, rect: [0, 0, 2.5, 10]}
  - {id: 2, label: kitchen, name: Kitchen, rect: [2.5, 0, 7, 4.5]}
  - {id: 3, label: bedroom, name: Bedroom-1, rect: [7, 0, 11, 4.5]}
  - {id: 4, label: living_room, name: Living-Room, rect: [2.5, 4.5, 11, 10]}
  - {id: 5, label: bedroom, name: Bedroom-2, rect: [-4, 5, 0, 10]}
  - {id: 6, label: bathroom, name: Bathroom, rect: [-3, 1, 0, 5]}
doors:
  - {name: D1, from: [2.5, 1.5], to: [2.5, 2.4]}
  - {name: D2, from: [2.5, 7.0], to: [2.5, 8.2]}
  - {name: D3, from: [0, 7.0], to: [0, 7.9]}
  - {name: D4, from: [0, 2.0], to: [0, 2.8]}
  - {name: D5, from: [5.0, 4.5], to: [6.2, 4.5]}
  - {name: D6, from: [9.0, 4.5], to: [9.9, 4.5]}
furniture:
  - {kind: counter, center: [4.6, 0.4], size: [3.4, 0.6], yaw: 0, height: 0.92}
  - {kind: cabinet, center: [6.6, 2.6], size: [1.0, 0.6], yaw: 1.5707963, height: 1.9}
  - {kind: table, center: [4.4, 2.6], size: [1.2, 0.8], yaw: 0, height: 0.75}
  - {kind: bed, center: [9.6, 1.4], size: [2.0, 1.6], yaw: 1.5707963, height: 0.55}
  - {kind: cabinet, center: [7.5, 3.6], size: [1.2, 0.6], yaw: 1.5707963, height: 1.9}
  - {kind: sofa, center: [7.0, 9.5], size: [2.2, 0.9], yaw: 0, height: 0.85}
  - {kind: table, center: [7.0, 7.8], size: [1.2, 0.6], yaw: 0, height: 0.45}
  - {kind: shelf, center: [10.7, 7.5], size: [2.0, 0.4], yaw: 1.5707963, height: 1.9}
  - {kind: screen, center: [3.2, 7.4], size: [1.2, 0.08], yaw: 1.5707963, height: 1.2}
  - {kind: bed, center: [-2.0, 9.0], size: [1.6, 2.0], yaw: 0, height: 0.55}
  - {kind: cabinet, center: [-3.6, 6.2], size: [1.0, 0.6], yaw: 1.5707963, height: 1.9}
  - {kind: cabinet, center: [-2.6, 1.4], size: [0.6, 0.6], yaw: 0, height: 0.9}
appearance:
  seed: 4242
  ceiling_height: 2.6
  door_height: 2.05
