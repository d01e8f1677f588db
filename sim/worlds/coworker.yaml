# The coworker scene (thesis 8.1, figure 8.1): a table and a shelf to clean, three tapes and a
# bin. Use it with a robot of model pr2_like (a PR2-like mobile manipulator).
name: coworker
rooms:
  - id: workshop
    polygon: [[0, 0], [6, 0], [6, 5], [0, 5]]
    door: [6.0, 4.0]
locations:
  - {id: table, position: [2.0, 2.5], radius: 1.1, furniture: work_table}
  - {id: shelf, position: [4.5, 4.0], radius: 0.9, furniture: work_shelf}
  - {id: bin_area, position: [4.5, 1.0], radius: 0.8}
furniture:
  - id: work_table
    type: table
    shape: {kind: box, size: [1.2, 0.8, 0.75]}
    position: [2.0, 2.5, 0.0]
    surface: true
    color: [0.55, 0.35, 0.2, 1]
  - id: work_shelf
    type: shelf
    shape: {kind: box, size: [1.0, 0.4, 1.0]}
    position: [4.5, 4.5, 0.0]
    surface: true
    color: [0.4, 0.25, 0.15, 1]
objects:
  - id: tape1
    type: tape
    shape: {kind: cylinder, radius: 0.05, height: 0.03}
    at: {on: work_table, offset: [-0.3, 0.1]}
    color: [0.9, 0.9, 0.2, 1]
  - id: tape2
    type: tape
    shape: {kind: cylinder, radius: 0.05, height: 0.03}
    at: {on: work_table, offset: [0.3, -0.1]}
    color: [0.2, 0.9, 0.2, 1]
  - id: tape3
    type: tape
    shape: {kind: cylinder, radius: 0.05, height: 0.03}
    at: {on: work_shelf}
    color: [0.9, 0.2, 0.9, 1]
  - id: bin
    type: bin
    shape: {kind: container, size: [0.4, 0.4, 0.5]}
    at: {position: [4.5, 0.7, 0.0]}
    container: true
    openable: false
    open: true
    opaque: true
    color: [0.3, 0.3, 0.3, 1]
