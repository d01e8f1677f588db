# The Sally and Anne room (thesis 3.1, figure 3.1): a small table with the ball, Sally's basket
# (open, opaque: its contents are seen only from above) and Anne's box (a lid; opaque).
name: sally_anne
rooms:
  - id: room
    polygon: [[0, 0], [6, 0], [6, 5], [0, 5]]
    door: [0.0, 4.3]
locations:
  - {id: table, position: [3.0, 3.0], radius: 1.0, furniture: small_table}
  - {id: basket_corner, position: [1.2, 1.2], radius: 0.9}
  - {id: box_corner, position: [4.8, 1.2], radius: 0.9}
  - {id: doorway, position: [0.6, 4.3], radius: 0.6}
furniture:
  - id: small_table
    type: table
    shape: {kind: box, size: [0.8, 0.6, 0.7]}
    position: [3.0, 3.0, 0.0]
    surface: true
    color: [0.55, 0.35, 0.2, 1]
objects:
  - id: ball
    type: ball
    shape: {kind: sphere, radius: 0.06}
    at: {on: small_table}
    color: [0.9, 0.1, 0.1, 1]
  - id: basket
    type: basket
    shape: {kind: container, size: [0.4, 0.4, 0.3]}
    at: {position: [1.2, 1.2, 0.0]}
    container: true
    openable: false
    open: true
    opaque: true
    color: [0.8, 0.6, 0.3, 1]
  - id: box
    type: box
    shape: {kind: container, size: [0.45, 0.45, 0.35]}
    at: {position: [4.8, 1.2, 0.0]}
    container: true
    openable: true
    open: false
    opaque: true
    color: [0.2, 0.4, 0.8, 1]
