# Greg's flat (thesis 4.4, figure 4.3): three locations, table, shelf and kitchen. The glass and
# the opaque bottle stand on the table; both can hold water (capacity 0 / 1).
name: greg
rooms:
  - id: living_room
    polygon: [[-3, -2], [3, -2], [3, 3], [-3, 3]]
    door: [-3.0, 0.0]
  - id: kitchen_room
    polygon: [[3, -2], [7, -2], [7, 3], [3, 3]]
locations:
  - {id: table, position: [1.0, 0.0], radius: 1.1, furniture: dining_table}
  - {id: shelf, position: [-2.0, 2.0], radius: 1.0, furniture: bookshelf}
  - {id: kitchen, position: [5.5, 1.0], radius: 1.3, furniture: kitchen_counter}
furniture:
  - id: dining_table
    type: table
    shape: {kind: box, size: [1.2, 0.8, 0.75]}
    position: [1.0, 0.0, 0.0]
    surface: true
    color: [0.55, 0.35, 0.2, 1]
  - id: bookshelf
    type: shelf
    shape: {kind: box, size: [1.0, 0.4, 1.2]}
    position: [-2.0, 2.6, 0.0]
    surface: true
    color: [0.4, 0.25, 0.15, 1]
  - id: kitchen_counter
    type: counter
    shape: {kind: box, size: [1.6, 0.6, 0.9]}
    position: [5.5, 2.5, 0.0]
    surface: true
    color: [0.7, 0.7, 0.7, 1]
objects:
  - id: glass
    type: glass
    shape: {kind: cylinder, radius: 0.04, height: 0.12}
    at: {on: dining_table, offset: [-0.2, -0.1]}
    container: true
    opaque: false
    color: [0.2, 0.4, 1.0, 0.6]
    attributes: {capacity: 0}
  - id: bottle
    type: bottle
    shape: {kind: cylinder, radius: 0.045, height: 0.28}
    at: {on: dining_table, offset: [0.2, -0.1]}
    container: true
    opaque: true
    color: [0.9, 0.1, 0.1, 1]
    attributes: {capacity: 1}   # full; the intention scenarios empty it while Greg is away (table 4.1)
