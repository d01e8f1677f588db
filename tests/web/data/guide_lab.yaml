# A small guide world for the tablet's destination picker (thesis 13.2.2): a corridor with a
# semantic map whose destinations are a lounge, a gate and a coffee shop.
name: guide_lab
description: Guide test world with a semantic map.
domain: household
world:
  name: guide_lab
  rooms:
    - {id: hall, polygon: [[0, 0], [12, 0], [12, 6], [0, 6]]}
  locations:
    - {id: entrance, position: [1, 3]}
  furniture:
    - {id: bench, type: furniture, shape: {kind: box, size: [1.5, 0.5, 0.45]}, position: [6, 5.2, 0], surface: true}
  objects:
    - {id: bag, type: object, shape: {kind: box, size: [0.3, 0.2, 0.3]}, at: {on: bench}}
  semantic_map:
    nodes:
      - {id: n_entrance, position: [1, 3]}
      - {id: n_mid, position: [6, 3]}
      - {id: lounge_1, position: [11, 1], destination: true, label: Lounge 1}
      - {id: gate_b18, position: [11, 5], destination: true, label: Gate B18}
      - {id: coffee_shop, position: [6, 1], destination: true, label: Coffee shop}
    edges: [[n_entrance, n_mid], [n_mid, lounge_1], [n_mid, gate_b18], [n_mid, coffee_shop]]
seed: 3
rate_hz: 10
duration: 20
agents:
  robot:
    id: robot
    start: {position: [2.0, 3.0], yaw: 0.0}
  humans:
    - id: traveller
      start: {position: [1.2, 2.4], yaw: 0.0}
