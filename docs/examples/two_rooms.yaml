# A complete, hand-written house file: a bedroom joined by a doorway to an open-plan
# living + dining room.  Load it with `sapnav sim show docs/examples/two_rooms.yaml --out out`.
format_version: 1
name: two-rooms
seed: null            # generated houses record their seed here
wall_height: 2.5      # metres; also the ceiling height
rooms:
  - id: r0
    areas:            # one area: an ordinary room
      - type: bedroom
        rects: [[0.0, 0.0, 4.0, 3.0]]      # x0, y0, x1, y1 in metres
    floor_colour: [176, 140, 104]
    wall_colour: [214, 222, 236]
  - id: r1
    areas:            # two areas with no wall between them: an open-plan room
      - type: living room
        rects: [[4.0, 0.0, 7.0, 3.0]]
      - type: dining room
        rects: [[7.0, 0.0, 9.0, 3.0]]
    floor_colour: [150, 120, 90]
    wall_colour: [236, 226, 206]
walls:                # centred on the segment, 0.1 m thick by default
  - {id: w0, x0: 0.0, y0: 0.0, x1: 9.0, y1: 0.0}
  - {id: w1, x0: 0.0, y0: 3.0, x1: 9.0, y1: 3.0}
  - {id: w2, x0: 0.0, y0: 0.0, x1: 0.0, y1: 3.0}
  - {id: w3, x0: 9.0, y0: 0.0, x1: 9.0, y1: 3.0}
  - {id: w4, x0: 4.0, y0: 0.0, x1: 4.0, y1: 3.0}
doors:                # a doorway cuts a gap in the wall; its frame is a `door` object
  - {id: d0, x: 4.0, y: 1.5, axis: y, width: 0.9, rooms: [r0, r1]}
objects:
  - {id: bed0, category: bed, room: r0, x: 1.2, y: 1.5, width: 1.6, depth: 2.0,
     front_yaw: 0.0, top: 0.55, colour: white, material: fabric, size: large,
     shape: rectangular}
  - {id: ns0, category: nightstand, room: r0, x: 0.35, y: 2.6, width: 0.45, depth: 0.4,
     top: 0.55, colour: brown, material: wood, size: small, shape: square}
  - {id: lamp0, category: lamp, room: r0, x: 0.35, y: 2.6, width: 0.2, depth: 0.2,
     bottom: 0.55, top: 1.05, supported_by: ns0, footprint_shape: round, colour: yellow,
     material: metal, size: small, shape: tall}
  - {id: pic0, category: picture, room: r0, x: 2.0, y: 2.96, width: 0.8, depth: 0.1,
     front_yaw: -1.5708, bottom: 1.2, top: 1.7, wall_mounted: true, colour: red,
     material: wood, size: medium, shape: rectangular}
  - {id: sofa0, category: couch, room: r1, x: 5.5, y: 0.6, width: 2.0, depth: 0.9,
     front_yaw: 1.5708, top: 0.8, colour: blue, material: fabric, size: large,
     shape: rectangular}
  - {id: table0, category: dining table, room: r1, x: 8.0, y: 1.5, width: 1.0, depth: 1.4,
     top: 0.75, colour: brown, material: wood, size: medium, shape: rectangular}
  - {id: bottle0, category: bottle, room: r1, x: 8.0, y: 1.5, width: 0.08, depth: 0.08,
     bottom: 0.75, top: 1.0, supported_by: table0, footprint_shape: round, colour: green,
     material: glass, size: small, shape: tall}
