# The floor of the paper's experiment (Sec. IV, Fig. 3-4): Lab-1 with TR1 (into Lab-2) and
# TR2 (into the corridor); a 30 m corridor closed at both ends with TR2 and TR3; Lab-2 with
# TR3 and TR1, so that Lab-1 -> corridor -> Lab-2 -> TR1 closes a loop. The cabinets and desks
# with gaps between them make false laser gaps that image verification must reject.
semex_world: 1
name: paper-floor
resolution: 0.05
wall_thickness: 0.15
margin: 0.5
regions:
  - {id: 1, label: lab, name: Lab-1, rect: [3.0, 2.2, 11.0, 10.0]}
  - {id: 2, label: corridor, name: Corridor, rect: [0.0, 0.0, 30.0, 2.2]}
  - {id: 3, label: lab, name: Lab-2, rect: [11.0, 2.2, 20.0, 10.0]}
doors:
  - {name: TR1, from: [11.0, 6.4], to: [11.0, 7.4]}
  - {name: TR2, from: [6.2, 2.2], to: [7.2, 2.2]}
  - {name: TR3, from: [16.4, 2.2], to: [17.4, 2.2]}
furniture:
  # Lab-1: cabinets along the north wall with a 1 m gap (a false gap), desks, shelves, a table.
  - {kind: cabinet, center: [4.2, 9.6], size: [1.6, 0.6], yaw: 0, height: 1.1}
  - {kind: cabinet, center: [6.8, 9.6], size: [1.6, 0.6], yaw: 0, height: 1.1}
  - {kind: shelf, center: [9.5, 9.7], size: [1.6, 0.4], yaw: 0, height: 1.9}
  - {kind: shelf, center: [3.3, 6.0], size: [1.8, 0.4], yaw: 1.5707963, height: 2.0}
  - {kind: desk, center: [3.5, 3.6], size: [1.6, 0.8], yaw: 1.5707963, height: 0.75}
  - {kind: desk, center: [10.5, 4.0], size: [1.4, 0.7], yaw: 1.5707963, height: 0.75}
  - {kind: table, center: [7.0, 6.2], size: [1.8, 1.0], yaw: 0, height: 0.75}
  - {kind: plant, center: [10.5, 9.5], size: [0.45, 0.45], yaw: 0, height: 1.2}
  # Lab-2: two desks in a row with a 1.1 m gap (a false gap), shelves, a counter, a table.
  - {kind: desk, center: [13.0, 9.5], size: [1.6, 0.8], yaw: 0, height: 0.75}
  - {kind: desk, center: [15.7, 9.5], size: [1.6, 0.8], yaw: 0, height: 0.75}
  - {kind: shelf, center: [19.7, 8.0], size: [2.0, 0.4], yaw: 1.5707963, height: 2.0}
  - {kind: counter, center: [19.6, 4.2], size: [1.8, 0.6], yaw: 1.5707963, height: 0.92}
  - {kind: cabinet, center: [13.2, 2.7], size: [1.4, 0.6], yaw: 0, height: 1.0}
  - {kind: table, center: [16.0, 6.4], size: [2.0, 1.0], yaw: 0, height: 0.75}
  - {kind: screen, center: [18.4, 9.8], size: [1.2, 0.08], yaw: 0, height: 1.5}
  - {kind: plant, center: [11.6, 9.4], size: [0.45, 0.45], yaw: 0, height: 1.3}
appearance:
  seed: 2013
  ceiling_height: 2.8
  door_height: 2.1
