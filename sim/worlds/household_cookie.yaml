# The household of the cookie scenario (thesis 5.1.2, table 5.1): the house of the user study with,
# on the table, only the cookie box (closed, opaque, full), a mug and a bottle of water close to
# each other, and a pack of cookies on the kitchen shelf. No book is placed anywhere (5.1.2: "an
# intention, Reading the Book, without placing a book in the visible environment"), so the system
# finds no strategy for ReadBook and gives it probability 0 (5.3). The keys scenario's box, book
# and keys are in `household` (5.1.3).
name: household_cookie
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
  - id: cookies
    type: cookies
    shape: {kind: box, size: [0.15, 0.1, 0.06]}
    at: {on: kitchen_shelf}
    color: [0.6, 0.4, 0.2, 1]
