# A hand-written house that uses every feature of house-format.md's "What real homes have":
# a door to the outside, an open and a closed door, a window, books inside a bookcase, a toy
# in an open-top crib, an L-shaped sofa, a vase of two colours, a mug on a counter higher than
# the camera, a desk top on legs with a box under it, and a decoy hidden inside a closed box.
# tests/sim/test_house_features.py loads and renders it.
format_version: 1
name: real-home
wall_height: 2.5
rooms:
  - id: r0
    areas:
      - type: living room
        rects: [[0.0, 0.0, 5.0, 4.0]]
  - id: r1
    areas:
      - type: nursery
        rects: [[5.0, 0.0, 8.0, 4.0]]
walls:
  - {id: w0, x0: 0.0, y0: 0.0, x1: 8.0, y1: 0.0}
  - {id: w1, x0: 0.0, y0: 4.0, x1: 8.0, y1: 4.0}
  - {id: w2, x0: 0.0, y0: 0.0, x1: 0.0, y1: 4.0}
  - {id: w3, x0: 8.0, y0: 0.0, x1: 8.0, y1: 4.0}
  - {id: w4, x0: 5.0, y0: 0.0, x1: 5.0, y1: 4.0}
doors:
  - {id: d0, x: 5.0, y: 1.0, axis: y, rooms: [r0, r1]}                  # open (the default)
  - {id: d1, x: 5.0, y: 3.0, axis: y, rooms: [r0, r1], state: closed}   # blocks way and sight
  - {id: d2, x: 3.6, y: 0.0, axis: x, rooms: [r0, outside]}             # the front door
objects:
  # a window: a wall-mounted object of category window; bottom is the sill height
  - {id: win0, category: window, room: r0, x: 0.03, y: 2.0, width: 1.2, depth: 0.1,
     front_yaw: 0.0, bottom: 0.9, top: 2.0, wall_mounted: true, colour: white,
     material: glass, size: large, shape: rectangular}
  # an L-shaped sofa: two rectangles in the object frame (a along the front, b to its left)
  - {id: sofa0, category: sofa, room: r0, x: 1.5, y: 1.5, width: 2.0, depth: 1.6,
     front_yaw: 1.5708, top: 0.8, colour: grey, material: fabric, size: large,
     shape: rectangular, parts: [[-0.8, -1.0, -0.2, 1.0], [-0.2, 0.4, 0.8, 1.0]]}
  - {id: table0, category: coffee table, room: r0, x: 3.2, y: 2.0, width: 1.0, depth: 0.6,
     top: 0.45, colour: brown, material: wood, size: medium, shape: rectangular}
  # several colours: the first is `colour` (and the one rendered); each counts as true
  - {id: vase0, category: vase, room: r0, x: 3.2, y: 2.0, width: 0.15, depth: 0.15,
     bottom: 0.45, top: 0.75, supported_by: table0, footprint_shape: round,
     colours: [white, blue], material: ceramic, size: small, shape: tall}
  # a counter higher than the 0.88 m camera, and a mug on it: its sides are in view
  - {id: counter0, category: counter, room: r0, x: 0.35, y: 3.4, width: 1.0, depth: 0.6,
     top: 0.95, colour: white, material: stone, size: large, shape: rectangular}
  - {id: mug0, category: mug, room: r0, x: 0.5, y: 3.4, width: 0.09, depth: 0.09,
     bottom: 0.95, top: 1.05, supported_by: counter0, footprint_shape: round, colour: red,
     material: ceramic, size: small, shape: round}
  # books inside an open-front bookcase, on a shelf at its front
  - {id: bk0, category: bookshelf, room: r0, x: 3.0, y: 3.8, width: 1.0, depth: 0.35,
     front_yaw: -1.5708, top: 1.8, colour: brown, material: wood, size: large, shape: tall}
  - {id: book0, category: book, room: r0, x: 2.8, y: 3.66, width: 0.3, depth: 0.1,
     front_yaw: -1.5708, bottom: 0.4, top: 0.65, supported_by: bk0, colour: green,
     material: fabric, size: small, shape: rectangular}
  - {id: book1, category: book, room: r0, x: 3.2, y: 3.66, width: 0.25, depth: 0.1,
     front_yaw: -1.5708, bottom: 1.0, top: 1.25, supported_by: bk0, colour: red,
     materials: [fabric, wood], size: small, shape: rectangular}
  # a closed box with a decoy inside: no camera can see it, so it must say hidden: true
  - {id: box0, category: box, room: r0, x: 4.4, y: 2.6, width: 0.5, depth: 0.5, top: 0.45,
     colour: beige, material: wood, size: medium, shape: square}
  - {id: toy1, category: toy, room: r0, x: 4.4, y: 2.6, width: 0.2, depth: 0.2, bottom: 0.05,
     top: 0.3, supported_by: box0, hidden: true, colour: yellow, material: fabric,
     size: small, shape: round}
  # a crib hollowed down to its mattress (open_top), with a toy in it
  - {id: crib0, category: crib, room: r1, x: 6.5, y: 3.4, width: 1.2, depth: 0.7,
     front_yaw: -1.5708, top: 0.8, open_top: 0.35, colour: white, material: wood,
     size: large, shape: rectangular}
  - {id: toy0, category: toy, room: r1, x: 6.5, y: 3.4, width: 0.25, depth: 0.25,
     bottom: 0.35, top: 0.55, supported_by: crib0, colour: pink, material: fabric,
     size: small, shape: round}
  - {id: rug0, category: rug, room: r1, x: 6.2, y: 1.5, width: 1.0, depth: 1.0, top: 0.01,
     colour: blue, material: fabric, size: medium, shape: rectangular}
  # a desk whose top is a 4 cm slab on legs: the box under it shows, the bottle stands on it
  - {id: desk0, category: desk, room: r1, x: 7.4, y: 1.6, width: 1.2, depth: 0.7,
     front_yaw: 3.1416, top: 0.75, slab: 0.04, colour: white, material: wood, size: medium,
     shape: rectangular}
  - {id: box1, category: box, room: r1, x: 7.45, y: 1.6, width: 0.4, depth: 0.4, top: 0.3,
     colour: orange, material: plastic, size: small, shape: square}
  - {id: bottle0, category: bottle, room: r1, x: 7.4, y: 1.95, width: 0.08, depth: 0.08,
     bottom: 0.75, top: 1.0, supported_by: desk0, footprint_shape: round, colour: green,
     material: glass, size: small, shape: tall}
