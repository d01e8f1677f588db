# The household of the user study (thesis 5.1, figures 5.1 and 5.2): a kitchen shelf, a table,
# a sofa and a chair. On the table: the cookie box, a mug and a water bottle close to each
# other, and a box on the side people approach from (the hallway, -x) that hides the book and
# the keys behind it from them, while they stay visible from the sofa. Cookies on the shelf.
name: household
rooms:
  - id: living_room
    polygon: [[0, 0], [7, 0], [7, 6], [0, 6]]
    door: [0.0, 2.5]
locations:
  - {id: hallway, position: [0.7, 2.5], radius: 0.7}
  - {id: table, position: [3.5, 2.5], radius: 1.2, furniture: dining_table}
  - {id: kitchen, position: [6.0, 0.9], radius: 1.0, furniture: kitchen_shelf}
  - {id: sofa, position: [3.5, 5.0], radius: 0.9, furniture: couch}
  - {id: chair, position: [5.0, 2.5], radius: 0.5, furniture: armchair}
furniture:
  - id: dining_table
    type: table
    shape: {kind: box, size: [1.4, 0.8, 0.72]}
    position: [3.5, 2.5, 0.0]
    surface: true
    color: [0.55, 0.35, 0.2, 1]
  - id: kitchen_shelf
    type: shelf
    shape: {kind: box, size: [1.2, 0.4, 1.0]}
    position: [6.0, 0.3, 0.0]
    surface: true
    color: [0.8, 0.8, 0.8, 1]
  - id: couch
    type: sofa
    shape: {kind: box, size: [2.0, 0.8, 0.45]}
    position: [3.5, 5.4, 0.0]
    color: [0.3, 0.5, 0.3, 1]
  - id: armchair
    type: chair
    shape: {kind: box, size: [0.5, 0.5, 0.45]}
    position: [5.0, 2.5, 0.0]
    color: [0.5, 0.3, 0.3, 1]
objects:
  - id: cookie_box
    type: cookie_box
    shape: {kind: container, size: [0.22, 0.16, 0.1]}
    at: {on: dining_table, offset: [0.35, -0.2]}
    container: true
    openable: true
    open: false
    opaque: true
    color: [0.9, 0.7, 0.2, 1]
    attributes: {capacity: 1}
  - id: mug
    type: mug
    shape: {kind: cylinder, radius: 0.045, height: 0.1}
    at: {on: dining_table, offset: [0.1, 0.2]}
    container: true
    opaque: true
    color: [0.9, 0.9, 0.9, 1]
    attributes: {capacity: 0, temperature: cold}
  - id: water_bottle
    type: bottle
    shape: {kind: cylinder, radius: 0.04, height: 0.26}
    at: {on: dining_table, offset: [0.55, -0.05]}
    container: true
    opaque: false
    color: [0.5, 0.8, 1.0, 0.6]
    attributes: {capacity: 1}
  - id: box
    type: box
    shape: {kind: container, size: [0.3, 0.5, 0.4]}
    at: {on: dining_table, offset: [-0.45, 0.1]}
    container: true
    openable: false
    open: true
    opaque: true
    color: [0.6, 0.45, 0.3, 1]
  - id: book
    type: book
    shape: {kind: box, size: [0.22, 0.16, 0.04]}
    at: {on: dining_table, offset: [-0.15, 0.15]}
    color: [0.2, 0.2, 0.7, 1]
  - id: keys
    type: keys
    shape: {kind: box, size: [0.08, 0.04, 0.02]}
    at: {on: dining_table, offset: [-0.15, -0.05]}
    color: [0.8, 0.8, 0.1, 1]
  - id: cookies
    type: cookies
    shape: {kind: box, size: [0.15, 0.1, 0.06]}
    at: {on: kitchen_shelf}
    color: [0.6, 0.4, 0.2, 1]
