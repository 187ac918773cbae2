# Furniture tables of the seeded house generator (sapnav_bt/sim/generator.py).
#
# categories: per category, its size ranges in metres (w = width across the front, d = depth
#   along the front direction, h = height), the colours and materials it may take, its
#   footprint (box | round | any) and, for categories that may hang on a wall, ``mount``: the
#   range of the bottom height when wall mounted.
# rooms: per room type, the floor and wall colour palettes (RGB) and the items:
#   category, p (probability it appears; 1.0 = required), count [min, max], place (placement
#   alternatives tried in order: against_wall | along_wall (a long side to the wall) | corner |
#   centre | wall_mounted | on:<parent>/<parent> | beside:<parent>/<parent>), gap [min, max]
#   (distance to the parent for ``beside``) and side (any | front | lateral, for ``beside``).
categories:
  bed: {w: [0.9, 1.8], d: [1.9, 2.1], h: [0.45, 0.65], colours: [white, brown, grey, beige, blue, black], materials: [wood, fabric, metal], footprint: box}
  nightstand: {w: [0.4, 0.6], d: [0.35, 0.5], h: [0.45, 0.65], colours: [white, brown, black, grey, beige], materials: [wood, metal, plastic], footprint: any}
  dresser: {w: [0.8, 1.5], d: [0.4, 0.55], h: [0.7, 1.2], colours: [white, brown, black, grey, beige], materials: [wood, metal], footprint: box}
  wardrobe: {w: [0.8, 1.8], d: [0.5, 0.65], h: [1.8, 2.2], colours: [white, brown, black, grey, beige], materials: [wood, metal], footprint: box}
  crib: {w: [0.65, 0.8], d: [1.2, 1.4], h: [0.8, 1.0], colours: [white, brown, pink, blue, grey], materials: [wood, metal], footprint: box}
  toilet: {w: [0.38, 0.45], d: [0.6, 0.75], h: [0.7, 0.85], colours: [white, beige, grey, black], materials: [ceramic], footprint: box}
  sink: {w: [0.45, 0.9], d: [0.4, 0.6], h: [0.8, 0.95], colours: [white, grey, beige, black], materials: [ceramic, stone, metal], footprint: any}
  bathtub: {w: [1.5, 1.8], d: [0.7, 0.85], h: [0.5, 0.6], colours: [white, beige, grey], materials: [ceramic, plastic, stone], footprint: box}
  shower: {w: [0.8, 1.0], d: [0.8, 1.0], h: [1.9, 2.1], colours: [white, grey, blue], materials: [glass, ceramic, plastic], footprint: box}
  towel: {w: [0.3, 0.7], d: [0.2, 0.35], h: [0.05, 0.5], colours: [white, blue, red, green, yellow, pink, grey, beige, orange, purple], materials: [fabric], footprint: box, mount: [0.8, 1.3]}
  mirror: {w: [0.4, 1.0], d: [0.03, 0.05], h: [0.5, 1.0], colours: [white, black, grey, brown, yellow], materials: [glass], footprint: any, mount: [1.0, 1.3]}
  stove: {w: [0.6, 0.9], d: [0.6, 0.65], h: [0.85, 0.95], colours: [white, black, grey], materials: [metal], footprint: box}
  refrigerator: {w: [0.6, 0.9], d: [0.65, 0.8], h: [1.6, 2.0], colours: [white, black, grey, red, beige], materials: [metal, plastic], footprint: box}
  microwave: {w: [0.45, 0.55], d: [0.3, 0.4], h: [0.25, 0.32], colours: [white, black, grey], materials: [metal, plastic], footprint: box}
  dishwasher: {w: [0.45, 0.6], d: [0.55, 0.6], h: [0.82, 0.88], colours: [white, grey, black], materials: [metal], footprint: box}
  counter: {w: [1.0, 2.4], d: [0.6, 0.65], h: [0.88, 0.95], colours: [white, grey, black, brown, beige], materials: [stone, wood, metal], footprint: box}
  kitchen island: {w: [1.2, 1.8], d: [0.8, 1.0], h: [0.88, 0.95], colours: [white, grey, black, brown, blue], materials: [stone, wood], footprint: box}
  sofa: {w: [1.6, 2.4], d: [0.8, 1.0], h: [0.75, 0.95], colours: [grey, blue, beige, brown, green, red, black], materials: [fabric, leather], footprint: box}
  armchair: {w: [0.7, 0.95], d: [0.7, 0.9], h: [0.8, 1.05], colours: [grey, blue, beige, brown, green, red, yellow], materials: [fabric, leather, wicker], footprint: box}
  coffee table: {w: [0.8, 1.3], d: [0.5, 0.8], h: [0.35, 0.5], colours: [brown, white, black, grey], materials: [wood, glass, metal, stone], footprint: any}
  tv: {w: [0.8, 1.4], d: [0.06, 0.2], h: [0.5, 0.85], colours: [black, grey, white], materials: [plastic, metal], footprint: box, mount: [0.9, 1.3]}
  tv stand: {w: [1.0, 1.8], d: [0.35, 0.5], h: [0.4, 0.6], colours: [black, brown, white, grey], materials: [wood, metal, glass], footprint: box}
  fireplace: {w: [1.0, 1.6], d: [0.4, 0.6], h: [1.0, 1.3], colours: [white, grey, black, brown, red], materials: [stone, metal], footprint: box}
  dining table: {w: [1.2, 2.0], d: [0.8, 1.0], h: [0.72, 0.78], colours: [brown, white, black, grey], materials: [wood, glass, metal, stone], footprint: any}
  chair: {w: [0.42, 0.55], d: [0.45, 0.55], h: [0.8, 1.0], colours: [brown, white, black, grey, red, blue, green, yellow], materials: [wood, metal, plastic, fabric, wicker], footprint: box}
  sideboard: {w: [1.2, 1.8], d: [0.4, 0.5], h: [0.75, 0.9], colours: [brown, white, black, grey], materials: [wood, metal], footprint: box}
  desk: {w: [1.0, 1.6], d: [0.55, 0.75], h: [0.72, 0.78], colours: [brown, white, black, grey], materials: [wood, metal, glass], footprint: box}
  office chair: {w: [0.55, 0.65], d: [0.55, 0.65], h: [0.9, 1.2], colours: [black, grey, blue, red, white], materials: [fabric, leather, plastic], footprint: any}
  computer: {w: [0.3, 0.6], d: [0.2, 0.3], h: [0.02, 0.45], colours: [black, grey, white], materials: [plastic, metal], footprint: box}
  bookshelf: {w: [0.6, 1.2], d: [0.28, 0.4], h: [1.5, 2.0], colours: [brown, white, black, grey], materials: [wood, metal], footprint: box}
  shelf: {w: [0.5, 1.0], d: [0.25, 0.4], h: [0.6, 1.3], colours: [brown, white, black, grey, yellow, blue], materials: [wood, metal, plastic], footprint: box}
  filing cabinet: {w: [0.4, 0.5], d: [0.5, 0.65], h: [0.7, 1.3], colours: [grey, black, white, beige], materials: [metal], footprint: box}
  washing machine: {w: [0.58, 0.62], d: [0.55, 0.62], h: [0.82, 0.88], colours: [white, grey, black], materials: [metal], footprint: box}
  dryer: {w: [0.58, 0.62], d: [0.55, 0.62], h: [0.82, 0.88], colours: [white, grey, black], materials: [metal], footprint: box}
  laundry basket: {w: [0.35, 0.55], d: [0.3, 0.45], h: [0.4, 0.65], colours: [white, beige, grey, blue, brown], materials: [wicker, plastic, fabric], footprint: any}
  ironing board: {w: [1.1, 1.4], d: [0.3, 0.4], h: [0.8, 0.95], colours: [white, grey, blue], materials: [metal, fabric], footprint: box}
  shoe rack: {w: [0.6, 1.0], d: [0.25, 0.35], h: [0.4, 0.9], colours: [brown, black, white, grey], materials: [wood, metal, plastic], footprint: box}
  coat rack: {w: [0.4, 0.55], d: [0.4, 0.55], h: [1.6, 1.9], colours: [brown, black, white], materials: [wood, metal], footprint: round}
  bench: {w: [0.9, 1.5], d: [0.35, 0.45], h: [0.42, 0.5], colours: [brown, black, white, grey], materials: [wood, metal, leather], footprint: box}
  lamp: {w: [0.2, 0.45], d: [0.2, 0.45], h: [0.3, 1.7], colours: [white, black, yellow, grey, beige, red, green, blue], materials: [metal, ceramic, glass, plastic, fabric], footprint: round}
  plant: {w: [0.25, 0.6], d: [0.25, 0.6], h: [0.3, 1.6], colours: [green], materials: [ceramic, plastic, wicker, stone], footprint: round}
  picture: {w: [0.3, 1.2], d: [0.02, 0.05], h: [0.3, 0.9], colours: [red, blue, green, yellow, black, white, orange, purple, brown, pink], materials: [wood, glass, metal, fabric], footprint: box, mount: [1.1, 1.6]}
  trash can: {w: [0.25, 0.45], d: [0.25, 0.45], h: [0.3, 0.75], colours: [grey, black, white, blue, green, red], materials: [metal, plastic], footprint: any}
  cabinet: {w: [0.5, 1.2], d: [0.35, 0.6], h: [0.7, 1.9], colours: [white, brown, grey, black, beige], materials: [wood, metal], footprint: box}
  rug: {w: [1.2, 2.5], d: [0.8, 1.8], h: [0.01, 0.02], colours: [red, blue, beige, grey, green, brown, purple, orange], materials: [fabric], footprint: any}
  clock: {w: [0.25, 0.45], d: [0.04, 0.06], h: [0.25, 0.45], colours: [white, black, brown, grey, yellow, red], materials: [wood, metal, plastic, glass], footprint: round, mount: [1.6, 1.9]}
  vase: {w: [0.1, 0.25], d: [0.1, 0.25], h: [0.2, 0.5], colours: [white, blue, red, green, yellow, black, purple], materials: [ceramic, glass, stone], footprint: round}
  bottle: {w: [0.06, 0.1], d: [0.06, 0.1], h: [0.2, 0.33], colours: [green, blue, white, brown, red], materials: [glass, plastic], footprint: round}
  cup: {w: [0.07, 0.09], d: [0.07, 0.09], h: [0.08, 0.12], colours: [white, red, blue, green, yellow, black], materials: [ceramic, glass, plastic], footprint: round}
  mug: {w: [0.08, 0.1], d: [0.08, 0.1], h: [0.09, 0.12], colours: [white, red, blue, green, yellow, black, orange], materials: [ceramic], footprint: round}
  bowl: {w: [0.12, 0.22], d: [0.12, 0.22], h: [0.05, 0.1], colours: [white, blue, red, green, black, yellow], materials: [ceramic, glass, wood, plastic], footprint: round}
  book: {w: [0.13, 0.22], d: [0.18, 0.3], h: [0.02, 0.06], colours: [red, blue, green, yellow, black, white, orange, purple, brown], materials: [fabric], footprint: box}
  box: {w: [0.2, 0.6], d: [0.2, 0.5], h: [0.15, 0.45], colours: [brown, white, red, blue, green, grey], materials: [plastic, wood, metal], footprint: box}
  pillow: {w: [0.35, 0.6], d: [0.3, 0.45], h: [0.1, 0.18], colours: [white, blue, red, green, yellow, grey, beige, pink, purple, orange], materials: [fabric, leather], footprint: box}
  toy: {w: [0.15, 0.35], d: [0.15, 0.35], h: [0.15, 0.4], colours: [red, blue, green, yellow, pink, orange, purple, brown], materials: [plastic, fabric, wood], footprint: any}
  toy chest: {w: [0.6, 1.0], d: [0.4, 0.55], h: [0.4, 0.6], colours: [red, blue, green, yellow, white, brown, pink], materials: [wood, plastic], footprint: box}
  treadmill: {w: [0.7, 0.9], d: [1.6, 2.0], h: [1.2, 1.45], colours: [black, grey], materials: [metal, plastic], footprint: box}
  exercise bike: {w: [0.5, 0.65], d: [0.9, 1.2], h: [1.1, 1.4], colours: [black, grey, red, white], materials: [metal, plastic], footprint: box}
  weights rack: {w: [0.8, 1.4], d: [0.4, 0.6], h: [0.7, 1.2], colours: [black, grey, red], materials: [metal], footprint: box}
  stool: {w: [0.35, 0.45], d: [0.35, 0.45], h: [0.45, 0.8], colours: [brown, black, white, grey, red], materials: [wood, metal, plastic, leather], footprint: round}
  piano: {w: [1.4, 1.6], d: [0.55, 0.65], h: [1.1, 1.3], colours: [black, brown, white], materials: [wood], footprint: box}
  printer: {w: [0.38, 0.5], d: [0.3, 0.45], h: [0.15, 0.3], colours: [white, black, grey], materials: [plastic], footprint: box}
  bicycle: {w: [0.5, 0.65], d: [1.5, 1.8], h: [0.9, 1.1], colours: [red, blue, black, green, white, yellow], materials: [metal], footprint: box}
  tool cabinet: {w: [0.8, 1.5], d: [0.45, 0.6], h: [0.9, 1.6], colours: [red, grey, black, blue], materials: [metal, wood], footprint: box}
  kettle: {w: [0.15, 0.22], d: [0.15, 0.22], h: [0.2, 0.28], colours: [white, black, grey, red], materials: [metal, plastic, glass], footprint: round}
  fruit bowl: {w: [0.22, 0.32], d: [0.22, 0.32], h: [0.08, 0.15], colours: [white, brown, green, blue, black], materials: [ceramic, wood, wicker, glass], footprint: round}
  speaker: {w: [0.15, 0.35], d: [0.15, 0.35], h: [0.2, 1.1], colours: [black, white, grey, brown], materials: [wood, plastic, metal], footprint: any}

rooms:
  bedroom:
    floor: [[150, 110, 75], [175, 140, 100], [120, 95, 70], [190, 180, 160], [140, 130, 125]]
    walls: [[225, 220, 205], [205, 215, 225], [230, 215, 215], [215, 225, 210], [235, 230, 220]]
    items:
      - {category: bed, p: 1.0, place: [against_wall, along_wall]}
      - {category: nightstand, p: 0.9, count: [1, 2], place: [beside:bed, against_wall], gap: [0.03, 0.08]}
      - {category: wardrobe, p: 0.6, place: [against_wall]}
      - {category: dresser, p: 0.55, place: [against_wall]}
      - {category: desk, p: 0.2, place: [against_wall]}
      - {category: chair, p: 0.3, place: [beside:desk, corner]}
      - {category: shelf, p: 0.3, place: [against_wall]}
      - {category: cabinet, p: 0.15, place: [against_wall]}
      - {category: bench, p: 0.15, place: [against_wall]}
      - {category: plant, p: 0.3, place: [corner]}
      - {category: laundry basket, p: 0.3, place: [corner, against_wall]}
      - {category: trash can, p: 0.2, place: [corner]}
      - {category: box, p: 0.3, place: [beside:bed/wardrobe/dresser, corner]}
      - {category: toy, p: 0.1, place: [beside:bed, corner]}
      - {category: speaker, p: 0.1, place: [corner, on:dresser/shelf]}
      - {category: rug, p: 0.4, place: [centre]}
      - {category: lamp, p: 0.8, count: [1, 2], place: [on:nightstand/dresser/desk, corner]}
      - {category: pillow, p: 0.7, count: [1, 2], place: [on:bed]}
      - {category: book, p: 0.4, place: [on:nightstand/desk/shelf]}
      - {category: cup, p: 0.15, place: [on:nightstand/desk]}
      - {category: mug, p: 0.15, place: [on:nightstand/desk]}
      - {category: vase, p: 0.2, place: [on:dresser/shelf]}
      - {category: picture, p: 0.6, count: [1, 2], place: [wall_mounted]}
      - {category: mirror, p: 0.3, place: [wall_mounted]}
      - {category: clock, p: 0.3, place: [wall_mounted]}
      - {category: tv, p: 0.15, place: [wall_mounted]}
  bathroom:
    floor: [[200, 200, 200], [180, 190, 200], [225, 220, 210], [150, 155, 160], [210, 200, 185]]
    walls: [[240, 240, 240], [210, 225, 235], [225, 235, 230], [235, 230, 215], [220, 220, 225]]
    items:
      - {category: toilet, p: 1.0, place: [against_wall]}
      - {category: sink, p: 1.0, place: [against_wall]}
      - {category: bathtub, p: 0.5, place: [against_wall]}
      - {category: shower, p: 0.5, place: [corner]}
      - {category: cabinet, p: 0.35, place: [against_wall]}
      - {category: shelf, p: 0.3, place: [against_wall]}
      - {category: laundry basket, p: 0.3, place: [corner]}
      - {category: trash can, p: 0.6, place: [corner, beside:toilet/sink]}
      - {category: plant, p: 0.15, place: [corner]}
      - {category: stool, p: 0.1, place: [corner]}
      - {category: rug, p: 0.3, place: [centre]}
      - {category: bottle, p: 0.5, count: [1, 2], place: [on:sink/cabinet/shelf]}
      - {category: cup, p: 0.2, place: [on:sink/shelf]}
      - {category: mirror, p: 0.9, place: [wall_mounted]}
      - {category: towel, p: 0.8, count: [1, 2], place: [wall_mounted, on:cabinet/shelf]}
      - {category: picture, p: 0.15, place: [wall_mounted]}
  kitchen:
    floor: [[200, 195, 185], [160, 160, 165], [185, 150, 110], [225, 225, 220], [120, 120, 125]]
    walls: [[240, 235, 220], [235, 240, 240], [230, 225, 210], [220, 230, 215], [245, 240, 230]]
    items:
      - {category: counter, p: 1.0, place: [against_wall]}
      - {category: stove, p: 1.0, place: [against_wall]}
      - {category: refrigerator, p: 1.0, place: [against_wall, corner]}
      - {category: sink, p: 0.8, place: [against_wall]}
      - {category: dishwasher, p: 0.6, place: [against_wall]}
      - {category: counter, p: 0.4, place: [against_wall]}
      - {category: cabinet, p: 0.5, place: [against_wall]}
      - {category: shelf, p: 0.25, place: [against_wall]}
      - {category: kitchen island, p: 0.3, place: [centre]}
      - {category: stool, p: 0.5, count: [1, 3], place: [beside:kitchen island/counter]}
      - {category: dining table, p: 0.12, place: [centre]}
      - {category: chair, p: 0.25, count: [1, 2], place: [beside:dining table/kitchen island, corner]}
      - {category: trash can, p: 0.8, place: [corner, beside:counter]}
      - {category: plant, p: 0.2, place: [corner]}
      - {category: box, p: 0.1, place: [corner]}
      - {category: microwave, p: 0.7, place: [on:counter/cabinet]}
      - {category: kettle, p: 0.6, place: [on:counter/stove/kitchen island]}
      - {category: bottle, p: 0.5, count: [1, 2], place: [on:counter/kitchen island/dining table]}
      - {category: cup, p: 0.35, place: [on:counter/kitchen island/dining table]}
      - {category: mug, p: 0.4, place: [on:counter/kitchen island/dining table]}
      - {category: bowl, p: 0.4, place: [on:counter/kitchen island/dining table]}
      - {category: fruit bowl, p: 0.4, place: [on:kitchen island/dining table/counter]}
      - {category: vase, p: 0.1, place: [on:kitchen island/dining table/shelf]}
      - {category: towel, p: 0.3, place: [on:counter, wall_mounted]}
      - {category: lamp, p: 0.1, place: [on:counter/shelf]}
      - {category: book, p: 0.15, place: [on:counter/shelf]}
      - {category: clock, p: 0.4, place: [wall_mounted]}
      - {category: picture, p: 0.2, place: [wall_mounted]}
      - {category: tv, p: 0.1, place: [wall_mounted]}
  living room:
    floor: [[150, 110, 75], [175, 140, 100], [120, 95, 70], [190, 180, 160], [100, 80, 60]]
    walls: [[235, 230, 215], [215, 220, 230], [230, 220, 200], [220, 230, 220], [240, 235, 230]]
    items:
      - {category: sofa, p: 1.0, place: [against_wall, along_wall]}
      - {category: coffee table, p: 0.8, place: [beside:sofa, centre], gap: [0.35, 0.5]}
      - {category: tv stand, p: 0.7, place: [against_wall]}
      - {category: armchair, p: 0.6, count: [1, 2], place: [beside:coffee table, corner, against_wall], gap: [0.25, 0.45]}
      - {category: bookshelf, p: 0.4, place: [against_wall]}
      - {category: shelf, p: 0.3, place: [against_wall]}
      - {category: sideboard, p: 0.2, place: [against_wall]}
      - {category: cabinet, p: 0.3, place: [against_wall]}
      - {category: fireplace, p: 0.2, place: [against_wall]}
      - {category: piano, p: 0.1, place: [against_wall]}
      - {category: chair, p: 0.2, place: [corner, against_wall]}
      - {category: stool, p: 0.1, place: [corner]}
      - {category: bench, p: 0.1, place: [against_wall]}
      - {category: lamp, p: 0.7, place: [corner, on:sideboard/shelf/cabinet]}
      - {category: plant, p: 0.6, count: [1, 2], place: [corner]}
      - {category: speaker, p: 0.3, count: [1, 2], place: [corner, beside:tv stand]}
      - {category: trash can, p: 0.15, place: [corner]}
      - {category: toy, p: 0.15, place: [beside:sofa/armchair, corner]}
      - {category: box, p: 0.15, place: [beside:sofa/shelf/bookshelf, corner]}
      - {category: rug, p: 0.6, place: [centre]}
      - {category: tv, p: 0.9, place: [on:tv stand, wall_mounted]}
      - {category: vase, p: 0.4, place: [on:coffee table/sideboard/tv stand/shelf]}
      - {category: book, p: 0.5, count: [1, 2], place: [on:coffee table/bookshelf/shelf]}
      - {category: cup, p: 0.2, place: [on:coffee table]}
      - {category: mug, p: 0.25, place: [on:coffee table]}
      - {category: bowl, p: 0.15, place: [on:coffee table/sideboard]}
      - {category: fruit bowl, p: 0.1, place: [on:coffee table/sideboard]}
      - {category: pillow, p: 0.6, count: [1, 3], place: [on:sofa/armchair]}
      - {category: picture, p: 0.8, count: [1, 3], place: [wall_mounted]}
      - {category: clock, p: 0.3, place: [wall_mounted]}
      - {category: mirror, p: 0.15, place: [wall_mounted]}
  dining room:
    floor: [[150, 110, 75], [175, 140, 100], [200, 190, 170], [130, 100, 80], [160, 150, 140]]
    walls: [[235, 225, 210], [225, 215, 205], [215, 225, 230], [240, 235, 225], [230, 230, 215]]
    items:
      - {category: dining table, p: 1.0, place: [centre]}
      - {category: chair, p: 1.0, count: [2, 6], place: [beside:dining table], gap: [0.0, 0.08]}
      - {category: sideboard, p: 0.5, place: [against_wall]}
      - {category: cabinet, p: 0.3, place: [against_wall]}
      - {category: shelf, p: 0.2, place: [against_wall]}
      - {category: plant, p: 0.5, place: [corner]}
      - {category: lamp, p: 0.3, place: [corner, on:sideboard]}
      - {category: vase, p: 0.4, place: [on:dining table/sideboard]}
      - {category: fruit bowl, p: 0.4, place: [on:dining table/sideboard]}
      - {category: bowl, p: 0.3, place: [on:dining table]}
      - {category: cup, p: 0.3, count: [1, 2], place: [on:dining table]}
      - {category: mug, p: 0.2, place: [on:dining table]}
      - {category: bottle, p: 0.3, place: [on:dining table/sideboard]}
      - {category: picture, p: 0.7, count: [1, 2], place: [wall_mounted]}
      - {category: clock, p: 0.3, place: [wall_mounted]}
      - {category: mirror, p: 0.2, place: [wall_mounted]}
  office:
    floor: [[150, 110, 75], [120, 120, 125], [175, 140, 100], [190, 180, 160], [90, 90, 100]]
    walls: [[230, 230, 225], [215, 220, 230], [235, 225, 210], [210, 220, 210], [240, 240, 235]]
    items:
      - {category: desk, p: 1.0, place: [against_wall]}
      - {category: office chair, p: 1.0, place: [beside:desk], gap: [0.0, 0.1]}
      - {category: bookshelf, p: 0.6, place: [against_wall]}
      - {category: filing cabinet, p: 0.5, place: [against_wall, beside:desk]}
      - {category: shelf, p: 0.3, place: [against_wall]}
      - {category: cabinet, p: 0.2, place: [against_wall]}
      - {category: armchair, p: 0.15, place: [corner]}
      - {category: chair, p: 0.2, place: [corner, against_wall]}
      - {category: trash can, p: 0.6, place: [beside:desk, corner]}
      - {category: plant, p: 0.4, place: [corner]}
      - {category: box, p: 0.3, place: [beside:desk/bookshelf/shelf, corner]}
      - {category: speaker, p: 0.1, place: [on:desk/shelf]}
      - {category: computer, p: 0.9, place: [on:desk]}
      - {category: printer, p: 0.4, place: [on:desk/filing cabinet/cabinet/shelf]}
      - {category: lamp, p: 0.5, place: [on:desk/shelf, corner]}
      - {category: book, p: 0.6, count: [1, 3], place: [on:desk/bookshelf/shelf]}
      - {category: mug, p: 0.4, place: [on:desk]}
      - {category: cup, p: 0.15, place: [on:desk]}
      - {category: bottle, p: 0.1, place: [on:desk]}
      - {category: picture, p: 0.5, place: [wall_mounted]}
      - {category: clock, p: 0.3, place: [wall_mounted]}
  hallway:
    floor: [[160, 150, 140], [175, 140, 100], [130, 130, 135], [200, 190, 170], [150, 110, 75]]
    walls: [[235, 230, 220], [225, 225, 225], [230, 220, 205], [215, 220, 225], [240, 238, 230]]
    items:
      - {category: shoe rack, p: 0.6, place: [against_wall]}
      - {category: coat rack, p: 0.5, place: [corner]}
      - {category: bench, p: 0.35, place: [against_wall]}
      - {category: cabinet, p: 0.3, place: [against_wall]}
      - {category: shelf, p: 0.2, place: [against_wall]}
      - {category: plant, p: 0.3, place: [corner]}
      - {category: lamp, p: 0.2, place: [corner, on:cabinet/shelf]}
      - {category: box, p: 0.1, place: [corner]}
      - {category: rug, p: 0.3, place: [centre]}
      - {category: vase, p: 0.15, place: [on:cabinet/shelf]}
      - {category: picture, p: 0.6, count: [1, 2], place: [wall_mounted]}
      - {category: mirror, p: 0.4, place: [wall_mounted]}
      - {category: clock, p: 0.2, place: [wall_mounted]}
  laundry room:
    floor: [[200, 200, 200], [160, 160, 165], [210, 200, 185], [180, 190, 200], [140, 140, 145]]
    walls: [[240, 240, 240], [225, 230, 235], [235, 230, 220], [220, 230, 225], [230, 230, 230]]
    items:
      - {category: washing machine, p: 1.0, place: [against_wall]}
      - {category: dryer, p: 0.7, place: [against_wall]}
      - {category: laundry basket, p: 0.8, place: [corner, against_wall]}
      - {category: ironing board, p: 0.4, place: [against_wall]}
      - {category: shelf, p: 0.5, place: [against_wall]}
      - {category: cabinet, p: 0.4, place: [against_wall]}
      - {category: sink, p: 0.3, place: [against_wall]}
      - {category: trash can, p: 0.2, place: [corner]}
      - {category: box, p: 0.3, place: [corner]}
      - {category: towel, p: 0.4, place: [on:dryer/washing machine/shelf, wall_mounted]}
      - {category: bottle, p: 0.4, place: [on:washing machine/dryer/shelf]}
  closet:
    floor: [[150, 110, 75], [175, 140, 100], [190, 180, 160], [140, 130, 125], [120, 95, 70]]
    walls: [[235, 230, 220], [230, 225, 215], [225, 225, 230], [240, 235, 225], [220, 220, 215]]
    items:
      - {category: shelf, p: 0.9, place: [against_wall]}
      - {category: wardrobe, p: 0.4, place: [against_wall]}
      - {category: shoe rack, p: 0.5, place: [against_wall]}
      - {category: dresser, p: 0.2, place: [against_wall]}
      - {category: cabinet, p: 0.3, place: [against_wall]}
      - {category: coat rack, p: 0.2, place: [corner]}
      - {category: laundry basket, p: 0.3, place: [corner]}
      - {category: box, p: 0.7, count: [1, 2], place: [corner, beside:shelf/wardrobe]}
      - {category: bicycle, p: 0.05, place: [against_wall]}
      - {category: box, p: 0.2, place: [on:shelf/cabinet]}
      - {category: mirror, p: 0.3, place: [wall_mounted]}
  nursery:
    floor: [[190, 180, 160], [175, 140, 100], [220, 200, 200], [200, 210, 220], [150, 110, 75]]
    walls: [[240, 220, 225], [215, 230, 240], [240, 235, 200], [220, 235, 215], [235, 225, 240]]
    items:
      - {category: crib, p: 1.0, place: [against_wall, along_wall]}
      - {category: dresser, p: 0.6, place: [against_wall]}
      - {category: toy chest, p: 0.6, place: [against_wall]}
      - {category: armchair, p: 0.4, place: [corner]}
      - {category: shelf, p: 0.4, place: [against_wall]}
      - {category: nightstand, p: 0.2, place: [beside:crib, against_wall]}
      - {category: laundry basket, p: 0.3, place: [corner]}
      - {category: trash can, p: 0.2, place: [corner]}
      - {category: box, p: 0.3, place: [beside:crib/dresser, corner]}
      - {category: toy, p: 0.9, count: [1, 3], place: [beside:crib/toy chest/armchair, corner, centre]}
      - {category: plant, p: 0.2, place: [corner]}
      - {category: rug, p: 0.5, place: [centre]}
      - {category: lamp, p: 0.4, place: [on:dresser/nightstand/shelf, corner]}
      - {category: book, p: 0.3, place: [on:shelf/dresser]}
      - {category: pillow, p: 0.2, place: [on:armchair]}
      - {category: toy, p: 0.3, place: [on:toy chest/shelf]}
      - {category: picture, p: 0.6, place: [wall_mounted]}
      - {category: clock, p: 0.2, place: [wall_mounted]}
  gym:
    floor: [[90, 90, 95], [60, 60, 65], [130, 130, 135], [150, 110, 75], [100, 110, 120]]
    walls: [[235, 235, 235], [215, 220, 225], [225, 225, 215], [220, 230, 220], [240, 240, 240]]
    items:
      - {category: exercise bike, p: 1.0, place: [against_wall, centre]}
      - {category: treadmill, p: 0.7, place: [against_wall]}
      - {category: weights rack, p: 0.7, place: [against_wall]}
      - {category: bench, p: 0.5, place: [centre, against_wall]}
      - {category: shelf, p: 0.2, place: [against_wall]}
      - {category: speaker, p: 0.3, place: [corner]}
      - {category: plant, p: 0.2, place: [corner]}
      - {category: trash can, p: 0.2, place: [corner]}
      - {category: rug, p: 0.3, place: [centre]}
      - {category: towel, p: 0.4, place: [on:bench/weights rack, wall_mounted]}
      - {category: bottle, p: 0.5, place: [on:bench/weights rack/shelf]}
      - {category: mirror, p: 0.7, place: [wall_mounted]}
      - {category: tv, p: 0.3, place: [wall_mounted]}
      - {category: clock, p: 0.3, place: [wall_mounted]}
  playroom:
    floor: [[200, 210, 220], [175, 140, 100], [220, 200, 170], [190, 220, 190], [150, 110, 75]]
    walls: [[240, 230, 200], [215, 230, 245], [240, 220, 230], [220, 240, 215], [235, 235, 235]]
    items:
      - {category: toy chest, p: 1.0, place: [against_wall]}
      - {category: toy, p: 1.0, count: [1, 4], place: [beside:toy chest/shelf, corner, centre]}
      - {category: shelf, p: 0.5, place: [against_wall]}
      - {category: desk, p: 0.2, place: [against_wall]}
      - {category: chair, p: 0.4, count: [1, 2], place: [beside:desk, corner]}
      - {category: bench, p: 0.2, place: [against_wall]}
      - {category: piano, p: 0.12, place: [against_wall]}
      - {category: stool, p: 0.2, place: [corner, beside:piano]}
      - {category: box, p: 0.5, place: [corner, beside:shelf/toy chest]}
      - {category: pillow, p: 0.3, place: [corner]}
      - {category: speaker, p: 0.2, place: [corner]}
      - {category: lamp, p: 0.3, place: [corner, on:shelf/desk]}
      - {category: rug, p: 0.6, place: [centre]}
      - {category: book, p: 0.3, place: [on:shelf/desk]}
      - {category: picture, p: 0.5, place: [wall_mounted]}
      - {category: tv, p: 0.3, place: [wall_mounted]}
      - {category: clock, p: 0.2, place: [wall_mounted]}
  library:
    floor: [[120, 95, 70], [150, 110, 75], [100, 80, 60], [175, 140, 100], [140, 60, 50]]
    walls: [[230, 220, 200], [210, 200, 185], [225, 225, 215], [215, 225, 215], [235, 230, 220]]
    items:
      - {category: bookshelf, p: 1.0, count: [2, 4], place: [against_wall]}
      - {category: armchair, p: 0.7, count: [1, 2], place: [corner, centre]}
      - {category: coffee table, p: 0.4, place: [beside:armchair, centre], gap: [0.25, 0.4]}
      - {category: desk, p: 0.3, place: [against_wall]}
      - {category: chair, p: 0.3, place: [beside:desk, corner]}
      - {category: sofa, p: 0.2, place: [against_wall]}
      - {category: piano, p: 0.15, place: [against_wall]}
      - {category: plant, p: 0.3, place: [corner]}
      - {category: rug, p: 0.5, place: [centre]}
      - {category: lamp, p: 0.7, place: [corner, on:desk/coffee table]}
      - {category: book, p: 1.0, count: [1, 4], place: [on:bookshelf/coffee table/desk]}
      - {category: mug, p: 0.2, place: [on:coffee table/desk]}
      - {category: pillow, p: 0.3, place: [on:armchair/sofa]}
      - {category: clock, p: 0.3, place: [wall_mounted]}
      - {category: picture, p: 0.4, place: [wall_mounted]}
  garage:
    floor: [[130, 130, 135], [110, 110, 115], [150, 150, 150], [100, 100, 100], [160, 155, 145]]
    walls: [[210, 210, 210], [200, 200, 195], [220, 215, 205], [190, 195, 200], [225, 225, 225]]
    items:
      - {category: tool cabinet, p: 0.8, place: [against_wall]}
      - {category: bicycle, p: 0.7, count: [1, 2], place: [against_wall]}
      - {category: shelf, p: 0.6, place: [against_wall]}
      - {category: cabinet, p: 0.3, place: [against_wall]}
      - {category: trash can, p: 0.5, place: [corner]}
      - {category: box, p: 0.7, count: [1, 3], place: [corner, beside:shelf/tool cabinet]}
      - {category: bottle, p: 0.3, place: [on:tool cabinet/shelf]}
      - {category: clock, p: 0.1, place: [wall_mounted]}
