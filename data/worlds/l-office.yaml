# An L-shaped corridor with offices and labs on both sides; doors between neighbouring rooms
# make two loops through rooms.
semex_world: 1
name: l-office
resolution: 0.05
wall_thickness: 0.15
margin: 0.5
regions:
  - {id: 1, label: corridor, name: Corridor, polygon: [[0, 0], [20, 0], [20, 14], [18, 14], [18, 2], [0, 2]]}
  - {id: 2, label: office, name: Office-1, rect: [0, 2, 4.5, 7]}
  - {id: 3, label: lab, name: Lab-1, rect: [4.5, 2, 9.5, 7]}
  - {id: 4, label: office, name: Office-2, rect: [9.5, 2, 14, 7]}
  - {id: 5, label: lab, name: Lab-2, rect: [14, 2, 18, 7]}
  - {id: 6, label: lab, name: Lab-3, rect: [0, -5.5, 6.5, 0]}
  - {id: 7, label: office, name: Office-3, rect: [6.5, -5.5, 12, 0]}
  - {id: 8, label: lab, name: Lab-4, rect: [20, 3, 25.5, 8]}
  - {id: 9, label: office, name: Office-4, rect: [20, 8, 25.5, 14]}
  - {id: 10, label: lab, name: Lab-5, rect: [12.5, 7, 18, 14]}
doors:
  - {name: D1, from: [1.6, 2], to: [2.6, 2]}
  - {name: D2, from: [6.4, 2], to: [7.4, 2]}
  - {name: D3, from: [11.2, 2], to: [12.2, 2]}
  - {name: D4, from: [15.4, 2], to: [16.4, 2]}
  - {name: D5, from: [2.4, 0], to: [3.4, 0]}
  - {name: D6, from: [8.6, 0], to: [9.6, 0]}
  - {name: D7, from: [20, 4.6], to: [20, 5.6]}
  - {name: D8, from: [20, 10.4], to: [20, 11.4]}
  - {name: D9, from: [18, 9.5], to: [18, 10.5]}
  - {name: D10, from: [4.5, 4.6], to: [4.5, 5.6]}
  - {name: D11, from: [22.2, 8], to: [23.2, 8]}
furniture:
  - {kind: desk, center: [1.2, 6.3], size: [1.6, 0.8], yaw: 0, height: 0.75}
  - {kind: shelf, center: [3.9, 6.6], size: [1.0, 0.4], yaw: 0, height: 1.9}
  - {kind: desk, center: [6.0, 6.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: desk, center: [8.4, 6.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [9.1, 3.8], size: [1.6, 0.4], yaw: 1.5707963, height: 2.0}
  - {kind: cabinet, center: [10.4, 6.5], size: [1.2, 0.6], yaw: 0, height: 1.1}
  - {kind: desk, center: [13.2, 4.8], size: [1.4, 0.7], yaw: 1.5707963, height: 0.75}
  - {kind: counter, center: [16.0, 6.5], size: [2.0, 0.6], yaw: 0, height: 0.92}
  - {kind: shelf, center: [0.4, -3.0], size: [2.0, 0.4], yaw: 1.5707963, height: 2.0}
  - {kind: table, center: [3.5, -3.2], size: [1.8, 1.0], yaw: 0, height: 0.75}
  - {kind: desk, center: [10.5, -5.0], size: [1.6, 0.8], yaw: 0, height: 0.75}
  - {kind: cabinet, center: [7.4, -5.0], size: [1.2, 0.6], yaw: 0, height: 1.1}
  - {kind: desk, center: [25.0, 4.5], size: [1.6, 0.8], yaw: 1.5707963, height: 0.75}
  - {kind: shelf, center: [23.5, 3.4], size: [1.6, 0.4], yaw: 0, height: 1.9}
  - {kind: desk, center: [24.9, 12.0], size: [1.4, 0.7], yaw: 1.5707963, height: 0.75}
  - {kind: plant, center: [21.0, 13.4], size: [0.45, 0.45], yaw: 0, height: 1.2}
  - {kind: table, center: [15.2, 10.5], size: [1.8, 1.0], yaw: 1.5707963, height: 0.75}
  - {kind: shelf, center: [13.0, 12.0], size: [1.8, 0.4], yaw: 1.5707963, height: 2.0}
  - {kind: screen, center: [16.0, 13.8], size: [1.2, 0.08], yaw: 0, height: 1.5}
appearance:
  seed: 77
  ceiling_height: 2.8
  door_height: 2.1
