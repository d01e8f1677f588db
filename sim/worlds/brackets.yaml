# The brackets workshop of thesis 9.6 (figure 9.1): four locations, a table and three work
# surfaces. Three brackets and the one glue bottle start on the table, along its middle line
# (reached from either long side: nobody walks around the table, out of its location, between a
# bracket and the glue), 0.33 m apart (more than intention recognition's sigma and leave margin:
# a hand on its way to one is not taking its neighbour). The MAMDP models
# (reasoning/mamdp/models/brackets.yaml) name a work surface by its location id (surface1 ..
# surface3): the location's furniture (work_surface1 ..) carries its status (none, cleaned,
# glued, completed). Greg's drink (a bottle and a glass on the counter, the DrinkWater intention
# of 9.7.1) is away from the four locations of the task, and so is the shelf with the manual
# (Greg's long unrelated intention), against the north wall behind the table.
name: brackets
rooms:
  - id: workshop
    polygon: [[0, 0], [8, 0], [8, 6], [0, 6]]
    door: [8.0, 5.0]
locations:
  - {id: table, position: [4.0, 3.0], radius: 1.0, furniture: work_table}
  - {id: surface1, position: [1.2, 1.2], radius: 0.9, furniture: work_surface1}
  - {id: surface2, position: [1.2, 4.8], radius: 0.9, furniture: work_surface2}
  - {id: surface3, position: [4.0, 0.8], radius: 0.9, furniture: work_surface3}   # no way between two surfaces crosses the table's location
  - {id: counter, position: [6.8, 4.8], radius: 0.8, furniture: drinks_counter}
  - {id: shelf, position: [4.0, 5.4], radius: 0.5, furniture: manual_shelf}
furniture:
  - id: work_table
    type: table
    shape: {kind: box, size: [1.2, 0.8, 0.75]}
    position: [4.0, 3.0, 0.0]
    surface: true
    color: [0.55, 0.35, 0.2, 1]
  - id: work_surface1
    type: work_surface
    shape: {kind: box, size: [0.9, 0.6, 0.9]}
    position: [1.2, 1.2, 0.0]
    surface: true
    color: [0.6, 0.6, 0.65, 1]
    attributes: {status: none}
  - id: work_surface2
    type: work_surface
    shape: {kind: box, size: [0.9, 0.6, 0.9]}
    position: [1.2, 4.8, 0.0]
    surface: true
    color: [0.6, 0.6, 0.65, 1]
    attributes: {status: none}
  - id: work_surface3
    type: work_surface
    shape: {kind: box, size: [0.9, 0.6, 0.9]}
    position: [4.0, 0.8, 0.0]
    surface: true
    color: [0.6, 0.6, 0.65, 1]
    attributes: {status: none}
  - id: drinks_counter
    type: counter
    shape: {kind: box, size: [0.8, 0.5, 0.9]}
    position: [6.8, 5.2, 0.0]
    surface: true
    color: [0.7, 0.7, 0.7, 1]
  - id: manual_shelf
    type: shelf
    shape: {kind: box, size: [0.8, 0.3, 1.2]}
    position: [4.0, 5.85, 0.0]
    surface: true
    color: [0.5, 0.4, 0.3, 1]
objects:
  - id: bracket1
    type: bracket
    shape: {kind: box, size: [0.12, 0.04, 0.08]}
    at: {on: work_table, offset: [-0.5, 0.0]}
    color: [0.8, 0.5, 0.1, 1]
  - id: bracket2
    type: bracket
    shape: {kind: box, size: [0.12, 0.04, 0.08]}
    at: {on: work_table, offset: [-0.17, 0.0]}
    color: [0.8, 0.5, 0.1, 1]
  - id: bracket3
    type: bracket
    shape: {kind: box, size: [0.12, 0.04, 0.08]}
    at: {on: work_table, offset: [0.17, 0.0]}
    color: [0.8, 0.5, 0.1, 1]
  - id: glue
    type: glue
    shape: {kind: cylinder, radius: 0.03, height: 0.15}
    at: {on: work_table, offset: [0.5, 0.0]}
    color: [0.95, 0.95, 0.9, 1]
  - id: glass
    type: glass
    shape: {kind: cylinder, radius: 0.04, height: 0.12}
    at: {on: drinks_counter, offset: [-0.15, 0.0]}
    container: true
    opaque: false
    color: [0.2, 0.4, 1.0, 0.6]
    attributes: {capacity: 0}
  - id: bottle
    type: bottle
    shape: {kind: cylinder, radius: 0.045, height: 0.28}
    at: {on: drinks_counter, offset: [0.15, 0.0]}
    container: true
    opaque: true
    color: [0.1, 0.5, 0.9, 1]
    attributes: {capacity: 1}
  - id: manual
    type: manual
    shape: {kind: box, size: [0.2, 0.15, 0.03]}
    at: {on: manual_shelf, offset: [0.0, 0.0]}
    color: [0.9, 0.2, 0.2, 1]
