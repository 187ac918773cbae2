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

  # -- categories of the dense world (furnishing: dense; classic rooms never use them) ----------
  side table: {w: [0.4, 0.6], d: [0.4, 0.6], h: [0.45, 0.65], colours: [brown, white, black, grey, beige], materials: [wood, metal, glass], footprint: any}
  console table: {w: [0.8, 1.3], d: [0.3, 0.4], h: [0.75, 0.85], colours: [brown, white, black, grey], materials: [wood, metal, glass], footprint: box}
  kitchen cabinet: {w: [0.6, 1.2], d: [0.55, 0.6], h: [0.85, 0.9], colours: [white, grey, brown, beige, black, blue], materials: [wood, metal], footprint: box}
  wall cabinet: {w: [0.6, 1.2], d: [0.3, 0.35], h: [0.6, 0.75], colours: [white, grey, brown, beige, black], materials: [wood, metal], footprint: box, mount: [1.45, 1.6]}
  bathroom cabinet: {w: [0.4, 0.7], d: [0.15, 0.2], h: [0.5, 0.7], colours: [white, grey, brown, beige], materials: [wood, metal, glass], footprint: box, mount: [1.2, 1.45]}
  vanity: {w: [0.6, 1.2], d: [0.45, 0.55], h: [0.8, 0.9], colours: [white, grey, brown, beige, black], materials: [wood, stone, ceramic], footprint: box}
  display cabinet: {w: [0.8, 1.2], d: [0.35, 0.45], h: [1.6, 1.9], colours: [brown, white, black, grey], materials: [wood, glass], footprint: box}
  shoe cabinet: {w: [0.6, 1.0], d: [0.3, 0.38], h: [0.8, 1.1], colours: [white, brown, grey, black], materials: [wood, metal], footprint: box}
  changing table: {w: [0.8, 1.0], d: [0.5, 0.6], h: [0.85, 0.95], colours: [white, brown, grey], materials: [wood], footprint: box}
  dressing table: {w: [0.8, 1.2], d: [0.4, 0.5], h: [0.72, 0.78], colours: [white, brown, black, beige], materials: [wood, glass], footprint: box}
  workbench: {w: [1.2, 1.8], d: [0.6, 0.75], h: [0.85, 0.95], colours: [brown, grey, black, red], materials: [wood, metal], footprint: box}
  ottoman: {w: [0.45, 0.8], d: [0.45, 0.6], h: [0.38, 0.45], colours: [grey, beige, brown, blue, green, black], materials: [fabric, leather], footprint: any}
  bean bag: {w: [0.7, 0.9], d: [0.7, 0.9], h: [0.5, 0.7], colours: [red, blue, green, grey, orange, purple, yellow], materials: [fabric, leather], footprint: round}
  rocking chair: {w: [0.6, 0.7], d: [0.8, 0.95], h: [0.95, 1.1], colours: [brown, white, black, grey], materials: [wood, wicker], footprint: box}
  high chair: {w: [0.5, 0.6], d: [0.6, 0.7], h: [0.9, 1.05], colours: [white, grey, brown, pink, blue], materials: [wood, plastic], footprint: box}
  floor lamp: {w: [0.3, 0.45], d: [0.3, 0.45], h: [1.4, 1.8], colours: [white, black, grey, beige, brown, yellow], materials: [metal, fabric, wood], footprint: round}
  table lamp: {w: [0.2, 0.35], d: [0.2, 0.35], h: [0.3, 0.55], colours: [white, black, grey, beige, yellow, blue, green, red], materials: [ceramic, metal, glass, fabric], footprint: round}
  desk lamp: {w: [0.15, 0.25], d: [0.15, 0.25], h: [0.35, 0.5], colours: [black, white, grey, red, blue, green], materials: [metal, plastic], footprint: round}
  wall lamp: {w: [0.15, 0.3], d: [0.1, 0.15], h: [0.2, 0.35], colours: [white, black, grey, yellow, brown], materials: [metal, glass, fabric], footprint: box, mount: [1.5, 1.8]}
  curtain: {w: [0.8, 1.6], d: [0.05, 0.1], h: [1.6, 2.1], colours: [white, beige, grey, blue, red, green, brown, yellow, purple, pink], materials: [fabric], footprint: box, mount: [0.15, 0.3]}
  blind: {w: [0.6, 1.2], d: [0.03, 0.06], h: [0.9, 1.3], colours: [white, beige, grey, brown, black], materials: [fabric, plastic, wood, metal], footprint: box, mount: [1.0, 1.2]}
  shower curtain: {w: [0.8, 1.5], d: [0.03, 0.05], h: [1.6, 1.9], colours: [white, blue, grey, green, pink, yellow], materials: [fabric, plastic], footprint: box, mount: [0.25, 0.4]}
  radiator: {w: [0.5, 1.4], d: [0.08, 0.12], h: [0.4, 0.7], colours: [white, grey, black, beige], materials: [metal], footprint: box, mount: [0.1, 0.2]}
  air conditioner: {w: [0.7, 1.0], d: [0.2, 0.3], h: [0.25, 0.32], colours: [white, grey, beige], materials: [plastic, metal], footprint: box, mount: [1.9, 2.1]}
  towel rack: {w: [0.4, 0.7], d: [0.08, 0.12], h: [0.05, 0.6], colours: [grey, white, black, yellow], materials: [metal, wood], footprint: box, mount: [0.9, 1.2]}
  range hood: {w: [0.6, 0.9], d: [0.45, 0.5], h: [0.3, 0.6], colours: [grey, black, white], materials: [metal, glass], footprint: box, mount: [1.55, 1.7]}
  whiteboard: {w: [0.6, 1.2], d: [0.02, 0.03], h: [0.45, 0.9], colours: [white], materials: [plastic, metal], footprint: box, mount: [1.0, 1.3]}
  bulletin board: {w: [0.45, 0.9], d: [0.02, 0.03], h: [0.35, 0.6], colours: [brown, beige, black, blue], materials: [wood, fabric], footprint: box, mount: [1.1, 1.4]}
  calendar: {w: [0.25, 0.4], d: [0.01, 0.02], h: [0.3, 0.5], colours: [white, red, blue, green, yellow], materials: [plastic], footprint: box, mount: [1.2, 1.5]}
  poster: {w: [0.4, 0.8], d: [0.01, 0.02], h: [0.5, 1.0], colours: [red, blue, green, yellow, black, white, orange, purple, pink], materials: [plastic, fabric], footprint: box, mount: [1.0, 1.4]}
  key holder: {w: [0.2, 0.35], d: [0.03, 0.06], h: [0.1, 0.2], colours: [brown, black, white, grey], materials: [wood, metal], footprint: box, mount: [1.3, 1.5]}
  spice rack: {w: [0.3, 0.5], d: [0.08, 0.12], h: [0.3, 0.45], colours: [brown, white, black, grey], materials: [wood, metal], footprint: box, mount: [1.2, 1.4]}
  blanket: {w: [0.6, 1.2], d: [0.4, 0.8], h: [0.03, 0.08], colours: [white, blue, red, green, grey, beige, brown, pink, purple, yellow], materials: [fabric], footprint: box}
  cushion: {w: [0.35, 0.5], d: [0.35, 0.5], h: [0.1, 0.16], colours: [white, blue, red, green, yellow, grey, beige, pink, purple, orange, brown], materials: [fabric, leather], footprint: box}
  stuffed animal: {w: [0.15, 0.35], d: [0.12, 0.3], h: [0.15, 0.4], colours: [brown, white, pink, blue, grey, yellow], materials: [fabric], footprint: any}
  doll: {w: [0.1, 0.2], d: [0.08, 0.15], h: [0.2, 0.4], colours: [pink, red, blue, yellow, purple, white], materials: [plastic, fabric], footprint: box}
  ball: {w: [0.15, 0.25], d: [0.15, 0.25], h: [0.15, 0.25], colours: [red, blue, green, yellow, orange, white, black], materials: [plastic, leather], footprint: round}
  toy car: {w: [0.1, 0.3], d: [0.15, 0.4], h: [0.08, 0.2], colours: [red, blue, green, yellow, orange, black], materials: [plastic, metal, wood], footprint: box}
  board game: {w: [0.25, 0.4], d: [0.25, 0.4], h: [0.05, 0.1], colours: [red, blue, green, yellow, orange, white, black], materials: [fabric, plastic], footprint: box}
  play mat: {w: [1.0, 1.6], d: [1.0, 1.6], h: [0.01, 0.02], colours: [blue, green, red, yellow, pink, grey], materials: [plastic, fabric], footprint: box}
  bath mat: {w: [0.5, 0.8], d: [0.4, 0.6], h: [0.01, 0.02], colours: [white, blue, grey, beige, green, pink], materials: [fabric], footprint: box}
  doormat: {w: [0.6, 0.9], d: [0.4, 0.6], h: [0.01, 0.02], colours: [brown, grey, black, beige], materials: [fabric], footprint: box}
  yoga mat: {w: [0.6, 0.65], d: [1.7, 1.85], h: [0.01, 0.02], colours: [purple, blue, green, pink, black, grey], materials: [rubber, plastic], footprint: box}
  shoe: {w: [0.2, 0.3], d: [0.25, 0.32], h: [0.08, 0.14], colours: [black, brown, white, grey, blue, red], materials: [leather, fabric, plastic], footprint: box}
  boots: {w: [0.2, 0.3], d: [0.25, 0.32], h: [0.25, 0.45], colours: [black, brown, grey, beige], materials: [leather, plastic], footprint: box}
  slippers: {w: [0.2, 0.28], d: [0.25, 0.3], h: [0.06, 0.1], colours: [grey, blue, pink, beige, white, brown], materials: [fabric], footprint: box}
  bag: {w: [0.3, 0.5], d: [0.15, 0.25], h: [0.25, 0.4], colours: [black, brown, beige, red, blue, grey], materials: [leather, fabric, plastic], footprint: box}
  backpack: {w: [0.28, 0.36], d: [0.18, 0.25], h: [0.4, 0.5], colours: [black, blue, red, grey, green], materials: [fabric], footprint: box}
  suitcase: {w: [0.4, 0.55], d: [0.22, 0.3], h: [0.55, 0.75], colours: [black, grey, blue, red, brown], materials: [plastic, fabric, leather], footprint: box}
  hat: {w: [0.25, 0.32], d: [0.25, 0.32], h: [0.1, 0.18], colours: [black, brown, beige, grey, blue, red], materials: [fabric, leather], footprint: round}
  clothes: {w: [0.3, 0.5], d: [0.25, 0.4], h: [0.05, 0.15], colours: [white, blue, red, green, grey, black, beige, pink, yellow], materials: [fabric], footprint: box}
  coat: {w: [0.4, 0.6], d: [0.3, 0.45], h: [0.06, 0.12], colours: [black, brown, beige, grey, blue, green, red], materials: [fabric, leather], footprint: box}
  umbrella stand: {w: [0.2, 0.3], d: [0.2, 0.3], h: [0.45, 0.6], colours: [black, grey, white, brown], materials: [metal, ceramic, wicker], footprint: round}
  umbrella: {w: [0.08, 0.12], d: [0.08, 0.12], h: [0.8, 0.95], colours: [black, blue, red, grey, green, yellow], materials: [fabric], footprint: round}
  basket: {w: [0.25, 0.45], d: [0.2, 0.35], h: [0.15, 0.35], colours: [beige, brown, white, grey], materials: [wicker, fabric, plastic], footprint: any}
  storage bin: {w: [0.35, 0.6], d: [0.3, 0.45], h: [0.25, 0.4], colours: [white, grey, blue, green, black], materials: [plastic], footprint: box}
  chest: {w: [0.7, 1.0], d: [0.4, 0.5], h: [0.45, 0.6], colours: [brown, white, black], materials: [wood, metal], footprint: box}
  photo frame: {w: [0.12, 0.25], d: [0.04, 0.08], h: [0.15, 0.3], colours: [black, white, brown, grey], materials: [wood, metal, glass], footprint: box}
  candle: {w: [0.05, 0.1], d: [0.05, 0.1], h: [0.08, 0.25], colours: [white, beige, red, yellow, purple], materials: [ceramic, glass], footprint: round}
  statue: {w: [0.1, 0.25], d: [0.1, 0.2], h: [0.2, 0.45], colours: [white, black, grey, brown, yellow], materials: [stone, ceramic, metal, wood], footprint: any}
  decoration: {w: [0.1, 0.25], d: [0.1, 0.25], h: [0.1, 0.3], colours: [white, red, blue, green, yellow, black, purple, orange], materials: [ceramic, glass, wood, metal], footprint: any}
  flower: {w: [0.15, 0.3], d: [0.15, 0.3], h: [0.25, 0.5], colours: [red, yellow, pink, white, purple, orange], materials: [glass, ceramic], footprint: round}
  globe: {w: [0.25, 0.35], d: [0.25, 0.35], h: [0.3, 0.45], colours: [blue, brown, beige], materials: [plastic, wood, metal], footprint: round}
  trophy: {w: [0.08, 0.15], d: [0.08, 0.15], h: [0.15, 0.35], colours: [yellow, grey, white], materials: [metal, glass, plastic], footprint: round}
  magazine: {w: [0.2, 0.23], d: [0.27, 0.3], h: [0.005, 0.02], colours: [red, blue, white, black, yellow, green], materials: [paper], footprint: box}
  paper stack: {w: [0.21, 0.3], d: [0.28, 0.35], h: [0.02, 0.1], colours: [white, beige], materials: [paper], footprint: box}
  folder: {w: [0.23, 0.28], d: [0.3, 0.34], h: [0.03, 0.08], colours: [blue, red, black, green, yellow, white], materials: [plastic], footprint: box}
  pen holder: {w: [0.07, 0.1], d: [0.07, 0.1], h: [0.1, 0.15], colours: [black, white, grey, blue, red], materials: [metal, plastic, ceramic, wood], footprint: round}
  laptop: {w: [0.3, 0.38], d: [0.22, 0.26], h: [0.2, 0.25], colours: [grey, black, white], materials: [metal, plastic], footprint: box}
  monitor: {w: [0.5, 0.7], d: [0.18, 0.24], h: [0.35, 0.5], colours: [black, grey, white], materials: [plastic, metal], footprint: box}
  keyboard: {w: [0.4, 0.46], d: [0.13, 0.16], h: [0.02, 0.04], colours: [black, white, grey], materials: [plastic, metal], footprint: box}
  computer mouse: {w: [0.06, 0.07], d: [0.1, 0.12], h: [0.03, 0.04], colours: [black, white, grey], materials: [plastic], footprint: box}
  telephone: {w: [0.12, 0.2], d: [0.15, 0.2], h: [0.06, 0.12], colours: [black, white, grey], materials: [plastic], footprint: box}
  headphones: {w: [0.16, 0.2], d: [0.08, 0.12], h: [0.18, 0.22], colours: [black, white, grey, red, blue], materials: [plastic, leather], footprint: box}
  router: {w: [0.15, 0.25], d: [0.1, 0.18], h: [0.03, 0.2], colours: [black, white], materials: [plastic], footprint: box}
  game console: {w: [0.26, 0.4], d: [0.2, 0.3], h: [0.05, 0.1], colours: [black, white], materials: [plastic], footprint: box}
  remote control: {w: [0.04, 0.06], d: [0.15, 0.2], h: [0.02, 0.03], colours: [black, grey, white], materials: [plastic], footprint: box}
  stereo: {w: [0.35, 0.45], d: [0.25, 0.35], h: [0.1, 0.2], colours: [black, grey, brown, white], materials: [plastic, wood, metal], footprint: box}
  guitar: {w: [0.35, 0.42], d: [0.1, 0.13], h: [0.95, 1.05], colours: [brown, black, red, white, yellow], materials: [wood], footprint: box}
  alarm clock: {w: [0.1, 0.18], d: [0.06, 0.1], h: [0.08, 0.14], colours: [black, white, red, blue, grey], materials: [plastic, metal], footprint: box}
  tissue box: {w: [0.12, 0.24], d: [0.11, 0.13], h: [0.08, 0.13], colours: [white, blue, pink, green, beige, yellow], materials: [paper], footprint: box}
  jewelry box: {w: [0.15, 0.25], d: [0.1, 0.18], h: [0.06, 0.12], colours: [brown, black, red, white, pink], materials: [wood, leather, metal], footprint: box}
  toiletry: {w: [0.04, 0.08], d: [0.04, 0.08], h: [0.1, 0.2], colours: [white, pink, blue, green, yellow, purple], materials: [plastic, glass], footprint: round}
  hair dryer: {w: [0.2, 0.25], d: [0.08, 0.1], h: [0.2, 0.25], colours: [black, white, pink, grey], materials: [plastic], footprint: box}
  soap dispenser: {w: [0.06, 0.09], d: [0.06, 0.09], h: [0.15, 0.2], colours: [white, grey, black, green, blue], materials: [plastic, ceramic, glass, metal], footprint: round}
  toothbrush: {w: [0.06, 0.08], d: [0.06, 0.08], h: [0.15, 0.2], colours: [white, blue, green, pink, red], materials: [plastic, ceramic, glass], footprint: round}
  toothpaste: {w: [0.04, 0.05], d: [0.16, 0.2], h: [0.03, 0.05], colours: [white, red, blue, green], materials: [plastic], footprint: box}
  shampoo: {w: [0.06, 0.1], d: [0.04, 0.06], h: [0.18, 0.25], colours: [white, blue, green, yellow, pink, black], materials: [plastic], footprint: box}
  toilet paper: {w: [0.1, 0.12], d: [0.1, 0.12], h: [0.1, 0.11], colours: [white], materials: [paper], footprint: round}
  toilet brush: {w: [0.1, 0.14], d: [0.1, 0.14], h: [0.35, 0.45], colours: [white, grey, black], materials: [plastic, metal, ceramic], footprint: round}
  bathroom scale: {w: [0.28, 0.33], d: [0.28, 0.33], h: [0.025, 0.04], colours: [white, black, grey], materials: [glass, plastic], footprint: box}
  toaster: {w: [0.25, 0.35], d: [0.15, 0.22], h: [0.18, 0.22], colours: [white, black, grey, red], materials: [metal, plastic], footprint: box}
  coffee machine: {w: [0.2, 0.32], d: [0.28, 0.4], h: [0.3, 0.42], colours: [black, grey, white, red], materials: [metal, plastic], footprint: box}
  blender: {w: [0.15, 0.2], d: [0.15, 0.2], h: [0.35, 0.45], colours: [white, black, grey, red], materials: [plastic, glass, metal], footprint: round}
  rice cooker: {w: [0.25, 0.3], d: [0.25, 0.3], h: [0.22, 0.28], colours: [white, grey, black], materials: [plastic, metal], footprint: round}
  pot: {w: [0.2, 0.3], d: [0.2, 0.3], h: [0.12, 0.22], colours: [grey, black, red, white, blue], materials: [metal, ceramic], footprint: round}
  pan: {w: [0.24, 0.32], d: [0.24, 0.32], h: [0.05, 0.08], colours: [black, grey, red], materials: [metal], footprint: round}
  plate: {w: [0.2, 0.28], d: [0.2, 0.28], h: [0.02, 0.03], colours: [white, blue, beige, black, green], materials: [ceramic, glass, plastic], footprint: round}
  drinking glass: {w: [0.06, 0.09], d: [0.06, 0.09], h: [0.1, 0.2], colours: [white, blue, green], materials: [glass], footprint: round}
  teapot: {w: [0.15, 0.22], d: [0.15, 0.22], h: [0.13, 0.2], colours: [white, blue, red, green, black], materials: [ceramic, metal, glass], footprint: round}
  jug: {w: [0.12, 0.16], d: [0.12, 0.16], h: [0.2, 0.28], colours: [white, blue, green], materials: [glass, ceramic, plastic], footprint: round}
  jar: {w: [0.08, 0.14], d: [0.08, 0.14], h: [0.1, 0.22], colours: [white, brown, red, green, yellow, blue], materials: [glass, ceramic, plastic], footprint: round}
  wine bottle: {w: [0.07, 0.09], d: [0.07, 0.09], h: [0.29, 0.33], colours: [green, red, brown, black], materials: [glass], footprint: round}
  water bottle: {w: [0.06, 0.08], d: [0.06, 0.08], h: [0.2, 0.27], colours: [blue, white, black, green, red, grey], materials: [plastic, metal], footprint: round}
  tin can: {w: [0.06, 0.1], d: [0.06, 0.1], h: [0.1, 0.15], colours: [red, green, yellow, white, blue, grey], materials: [metal], footprint: round}
  cutting board: {w: [0.3, 0.45], d: [0.2, 0.3], h: [0.015, 0.03], colours: [brown, white, green, black], materials: [wood, plastic], footprint: box}
  knife block: {w: [0.1, 0.15], d: [0.15, 0.22], h: [0.22, 0.3], colours: [brown, black, grey], materials: [wood, metal, plastic], footprint: box}
  utensil holder: {w: [0.1, 0.14], d: [0.1, 0.14], h: [0.15, 0.3], colours: [white, grey, black, brown], materials: [ceramic, metal, wood], footprint: round}
  dish rack: {w: [0.4, 0.5], d: [0.3, 0.38], h: [0.12, 0.2], colours: [grey, white, black], materials: [metal, plastic], footprint: box}
  paper towel: {w: [0.13, 0.16], d: [0.13, 0.16], h: [0.25, 0.33], colours: [white], materials: [paper], footprint: round}
  oven mitt: {w: [0.15, 0.2], d: [0.25, 0.32], h: [0.02, 0.04], colours: [red, grey, blue, white, green], materials: [fabric], footprint: box}
  tray: {w: [0.3, 0.5], d: [0.25, 0.35], h: [0.02, 0.05], colours: [brown, white, black, grey], materials: [wood, metal, plastic], footprint: any}
  placemat: {w: [0.4, 0.45], d: [0.28, 0.32], h: [0.005, 0.01], colours: [beige, white, grey, red, blue, green], materials: [fabric, plastic, wicker], footprint: box}
  detergent: {w: [0.15, 0.22], d: [0.1, 0.14], h: [0.22, 0.3], colours: [blue, orange, white, green, red], materials: [plastic], footprint: box}
  iron: {w: [0.12, 0.14], d: [0.25, 0.3], h: [0.13, 0.16], colours: [white, blue, grey, purple], materials: [plastic, metal], footprint: box}
  drying rack: {w: [0.55, 1.0], d: [0.5, 0.6], h: [0.9, 1.1], colours: [white, grey, black], materials: [metal, plastic], footprint: box}
  vacuum cleaner: {w: [0.25, 0.35], d: [0.25, 0.4], h: [0.3, 1.1], colours: [red, grey, black, blue, yellow, purple], materials: [plastic], footprint: any}
  mop: {w: [0.3, 0.4], d: [0.25, 0.35], h: [0.3, 1.2], colours: [blue, grey, red, green, yellow], materials: [plastic, metal], footprint: box}
  bucket: {w: [0.25, 0.32], d: [0.25, 0.32], h: [0.25, 0.32], colours: [red, blue, grey, green, yellow, black], materials: [plastic, metal], footprint: round}
  fan: {w: [0.3, 0.45], d: [0.3, 0.4], h: [0.4, 1.3], colours: [white, black, grey, blue], materials: [plastic, metal], footprint: round}
  heater: {w: [0.3, 0.6], d: [0.2, 0.3], h: [0.35, 0.65], colours: [white, grey, black], materials: [metal, plastic], footprint: box}
  rowing machine: {w: [0.5, 0.6], d: [1.9, 2.2], h: [0.5, 0.9], colours: [black, grey, brown], materials: [metal, wood], footprint: box}
  dumbbell: {w: [0.1, 0.15], d: [0.25, 0.4], h: [0.1, 0.15], colours: [black, grey, red, blue, pink], materials: [metal, plastic], footprint: box}
  exercise ball: {w: [0.55, 0.65], d: [0.55, 0.65], h: [0.55, 0.65], colours: [blue, red, grey, purple, green, pink, black], materials: [plastic], footprint: round}
  toolbox: {w: [0.35, 0.55], d: [0.2, 0.3], h: [0.18, 0.3], colours: [red, grey, black, blue, yellow], materials: [metal, plastic], footprint: box}
  ladder: {w: [0.4, 0.55], d: [0.1, 0.2], h: [1.3, 2.0], colours: [grey, white, yellow, brown], materials: [metal, wood], footprint: box}
  lawn mower: {w: [0.45, 0.6], d: [0.8, 1.2], h: [0.6, 1.0], colours: [red, green, black, orange, yellow], materials: [metal, plastic], footprint: box}
  tire: {w: [0.55, 0.7], d: [0.55, 0.7], h: [0.18, 0.25], colours: [black], materials: [rubber], footprint: round}
  paint can: {w: [0.16, 0.22], d: [0.16, 0.22], h: [0.18, 0.24], colours: [white, grey, blue, red, yellow], materials: [metal, plastic], footprint: round}
  stroller: {w: [0.5, 0.6], d: [0.8, 1.0], h: [0.95, 1.1], colours: [black, grey, blue, red, beige], materials: [fabric, metal], footprint: box}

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

# dense_rooms: the item lists of the dense world (GeneratorConfig.furnishing: dense, the
# default), as full as real homes: furniture as in `rooms`, then the small things that stand on
# it (books, lamps, mugs, photo frames, pillows, towels, toiletries, ...) and the things on the
# walls and the floor (pictures, curtains, radiators, shoes, bags, baskets). Light switches
# and sockets (in the vocabulary) are left out: a few pixels even from a metre away, they would
# make targets no camera resolves.
# Palettes come from `rooms`. `rooms` above stays as it was: the classic world, byte for byte.
dense_rooms:
  bedroom:
    items:
      - {category: bed, p: 1.0, place: [against_wall, along_wall]}
      - {category: nightstand, p: 0.95, count: [1, 2], place: [beside:bed, against_wall], gap: [0.03, 0.08]}
      - {category: wardrobe, p: 0.65, place: [against_wall]}
      - {category: dresser, p: 0.6, place: [against_wall]}
      - {category: desk, p: 0.25, place: [against_wall]}
      - {category: dressing table, p: 0.15, place: [against_wall]}
      - {category: chair, p: 0.5, place: [beside:desk/dressing table, corner, against_wall]}
      - {category: armchair, p: 0.15, place: [corner]}
      - {category: shelf, p: 0.35, place: [against_wall]}
      - {category: bookshelf, p: 0.15, place: [against_wall]}
      - {category: bench, p: 0.15, place: [beside:bed, against_wall], side: front}
      - {category: floor lamp, p: 0.25, place: [corner]}
      - {category: plant, p: 0.35, place: [corner, beside:dresser/wardrobe/bookshelf]}
      - {category: laundry basket, p: 0.35, place: [corner, against_wall]}
      - {category: trash can, p: 0.25, place: [corner]}
      - {category: fan, p: 0.15, place: [corner]}
      - {category: heater, p: 0.1, place: [against_wall]}
      - {category: box, p: 0.3, place: [beside:wardrobe/dresser, corner]}
      - {category: suitcase, p: 0.2, place: [beside:wardrobe/dresser, corner]}
      - {category: bag, p: 0.35, place: [beside:bed/dresser/desk, corner]}
      - {category: backpack, p: 0.15, place: [beside:desk/bed, corner]}
      - {category: slippers, p: 0.4, place: [beside:bed]}
      - {category: shoe, p: 0.45, count: [1, 3], place: [beside:bed/wardrobe/dresser, corner]}
      - {category: rug, p: 0.45, place: [centre]}
      - {category: pillow, p: 1.0, count: [1, 6], place: [on:bed]}
      - {category: cushion, p: 0.55, count: [1, 4], place: [on:bed/armchair/bench]}
      - {category: blanket, p: 0.76, count: [1, 3], place: [on:bed/armchair/bench]}
      - {category: stuffed animal, p: 0.28, place: [on:bed/shelf]}
      - {category: clothes, p: 0.62, count: [1, 4], place: [on:bed/chair/bench/dresser]}
      - {category: table lamp, p: 1.0, count: [1, 4], place: [on:nightstand/dresser/desk]}
      - {category: alarm clock, p: 0.62, count: [1, 3], place: [on:nightstand/dresser]}
      - {category: book, p: 0.97, count: [1, 6], place: [on:nightstand/desk/shelf/dresser/bookshelf]}
      - {category: photo frame, p: 0.76, count: [1, 5], place: [on:dresser/nightstand/shelf/desk]}
      - {category: mug, p: 0.28, place: [on:nightstand/desk]}
      - {category: drinking glass, p: 0.28, place: [on:nightstand]}
      - {category: water bottle, p: 0.21, place: [on:nightstand/desk]}
      - {category: tissue box, p: 0.42, place: [on:nightstand/dresser]}
      - {category: vase, p: 0.28, place: [on:dresser/shelf]}
      - {category: candle, p: 0.28, place: [on:dresser/nightstand/shelf]}
      - {category: jewelry box, p: 0.34, place: [on:dresser/dressing table]}
      - {category: toiletry, p: 0.42, count: [1, 5], place: [on:dresser/dressing table]}
      - {category: hair dryer, p: 0.13, place: [on:dressing table/dresser]}
      - {category: laptop, p: 0.28, place: [on:desk/bed]}
      - {category: basket, p: 0.21, place: [on:shelf/dresser]}
      - {category: decoration, p: 0.34, place: [on:shelf/dresser]}
      - {category: remote control, p: 0.13, place: [on:nightstand]}
      - {category: picture, p: 1.0, count: [1, 3], place: [wall_mounted]}
      - {category: mirror, p: 0.55, place: [wall_mounted]}
      - {category: clock, p: 0.42, place: [wall_mounted]}
      - {category: tv, p: 0.28, place: [wall_mounted]}
      - {category: curtain, p: 0.62, count: [1, 2], place: [wall_mounted]}
      - {category: blind, p: 0.28, place: [wall_mounted]}
      - {category: radiator, p: 0.62, place: [wall_mounted]}
      - {category: air conditioner, p: 0.28, place: [wall_mounted]}
      - {category: wall lamp, p: 0.28, count: [1, 2], place: [wall_mounted]}
  bathroom:
    items:
      - {category: toilet, p: 1.0, place: [against_wall]}
      - {category: sink, p: 1.0, place: [against_wall]}
      - {category: bathtub, p: 0.5, place: [against_wall]}
      - {category: shower, p: 0.5, place: [corner]}
      - {category: vanity, p: 0.25, place: [against_wall]}
      - {category: cabinet, p: 0.25, place: [against_wall]}
      - {category: shelf, p: 0.35, place: [against_wall]}
      - {category: laundry basket, p: 0.3, place: [corner]}
      - {category: trash can, p: 0.7, place: [corner, beside:toilet/sink]}
      - {category: toilet brush, p: 0.6, place: [beside:toilet], side: lateral}
      - {category: plant, p: 0.15, place: [corner]}
      - {category: stool, p: 0.1, place: [corner]}
      - {category: bathroom scale, p: 0.3, place: [corner]}
      - {category: bath mat, p: 0.6, place: [beside:bathtub/shower/sink, centre], gap: [0.0, 0.05]}
      - {category: rug, p: 0.15, place: [centre]}
      - {category: soap dispenser, p: 0.96, count: [1, 2], place: [on:sink/vanity]}
      - {category: toothbrush, p: 0.72, count: [1, 3], place: [on:sink/vanity/shelf]}
      - {category: toothpaste, p: 0.48, place: [on:sink/vanity/shelf]}
      - {category: toiletry, p: 0.72, count: [1, 4], place: [on:vanity/shelf/cabinet/sink]}
      - {category: shampoo, p: 0.72, count: [1, 4], place: [on:bathtub/shelf/vanity]}
      - {category: bottle, p: 0.42, count: [1, 3], place: [on:sink/cabinet/shelf]}
      - {category: toilet paper, p: 0.96, count: [1, 3], place: [on:toilet/shelf/cabinet]}
      - {category: tissue box, p: 0.3, place: [on:toilet/vanity/shelf]}
      - {category: towel, p: 1.0, count: [1, 3], place: [wall_mounted, on:cabinet/shelf/bathtub]}
      - {category: candle, p: 0.18, place: [on:bathtub/shelf/vanity]}
      - {category: hair dryer, p: 0.18, place: [on:vanity/shelf]}
      - {category: basket, p: 0.24, place: [on:shelf/cabinet/vanity]}
      - {category: cup, p: 0.24, place: [on:sink/shelf]}
      - {category: mirror, p: 1.0, place: [wall_mounted]}
      - {category: bathroom cabinet, p: 0.42, place: [wall_mounted]}
      - {category: towel rack, p: 0.66, place: [wall_mounted]}
      - {category: shower curtain, p: 0.36, place: [wall_mounted]}
      - {category: radiator, p: 0.42, place: [wall_mounted]}
      - {category: picture, p: 0.18, place: [wall_mounted]}
  kitchen:
    items:
      - {category: counter, p: 1.0, place: [against_wall]}
      - {category: stove, p: 1.0, place: [against_wall]}
      - {category: refrigerator, p: 1.0, place: [against_wall, corner]}
      - {category: sink, p: 0.8, place: [against_wall]}
      - {category: dishwasher, p: 0.6, place: [against_wall]}
      - {category: counter, p: 0.5, place: [against_wall]}
      - {category: kitchen cabinet, p: 0.6, count: [1, 2], place: [against_wall]}
      - {category: cabinet, p: 0.25, place: [against_wall]}
      - {category: shelf, p: 0.25, place: [against_wall]}
      - {category: kitchen island, p: 0.3, place: [centre]}
      - {category: stool, p: 0.5, count: [1, 3], place: [beside:kitchen island/counter]}
      - {category: dining table, p: 0.3, place: [centre]}
      - {category: chair, p: 0.55, count: [1, 4], place: [beside:dining table/kitchen island, corner]}
      - {category: trash can, p: 0.85, place: [corner, beside:counter/kitchen cabinet]}
      - {category: plant, p: 0.2, place: [corner]}
      - {category: box, p: 0.1, place: [corner]}
      - {category: bucket, p: 0.1, place: [corner]}
      - {category: rug, p: 0.15, place: [centre]}
      - {category: microwave, p: 1.0, count: [1, 4], place: [on:counter/kitchen cabinet/cabinet]}
      - {category: kettle, p: 0.93, count: [1, 4], place: [on:counter/stove/kitchen island/kitchen cabinet]}
      - {category: toaster, p: 0.7, count: [1, 4], place: [on:counter/kitchen cabinet]}
      - {category: coffee machine, p: 0.78, count: [1, 4], place: [on:counter/kitchen cabinet]}
      - {category: blender, p: 0.31, count: [1, 4], place: [on:counter/kitchen cabinet]}
      - {category: rice cooker, p: 0.23, count: [1, 4], place: [on:counter/kitchen cabinet]}
      - {category: knife block, p: 0.7, count: [1, 4], place: [on:counter/kitchen cabinet]}
      - {category: utensil holder, p: 0.7, count: [1, 4], place: [on:counter/kitchen cabinet/stove]}
      - {category: cutting board, p: 0.62, count: [1, 4], place: [on:counter/kitchen island/kitchen cabinet]}
      - {category: dish rack, p: 0.47, count: [1, 4], place: [on:counter/sink/kitchen cabinet]}
      - {category: paper towel, p: 0.62, count: [1, 4], place: [on:counter/kitchen island/kitchen cabinet]}
      - {category: soap dispenser, p: 0.62, count: [1, 4], place: [on:sink/counter]}
      - {category: pot, p: 0.78, count: [1, 5], place: [on:stove/counter]}
      - {category: pan, p: 0.62, count: [1, 4], place: [on:stove/counter]}
      - {category: jar, p: 0.85, count: [1, 6], place: [on:counter/kitchen cabinet/shelf]}
      - {category: bottle, p: 0.85, count: [1, 6], place: [on:counter/kitchen island/dining table/kitchen cabinet]}
      - {category: wine bottle, p: 0.31, count: [1, 4], place: [on:counter/kitchen island/dining table]}
      - {category: tin can, p: 0.31, count: [1, 5], place: [on:counter/shelf]}
      - {category: plate, p: 0.7, count: [1, 6], place: [on:counter/kitchen island/dining table]}
      - {category: cup, p: 0.54, count: [1, 4], place: [on:counter/kitchen island/dining table]}
      - {category: mug, p: 0.78, count: [1, 5], place: [on:counter/kitchen island/dining table/kitchen cabinet]}
      - {category: drinking glass, p: 0.54, count: [1, 5], place: [on:counter/kitchen island/dining table]}
      - {category: bowl, p: 0.62, count: [1, 4], place: [on:counter/kitchen island/dining table]}
      - {category: fruit bowl, p: 0.7, count: [1, 4], place: [on:kitchen island/dining table/counter]}
      - {category: teapot, p: 0.23, count: [1, 4], place: [on:counter/kitchen island/stove]}
      - {category: tray, p: 0.23, count: [1, 4], place: [on:counter/kitchen island]}
      - {category: oven mitt, p: 0.31, count: [1, 4], place: [on:counter/stove]}
      - {category: vase, p: 0.16, count: [1, 4], place: [on:kitchen island/dining table/shelf]}
      - {category: plant, p: 0.31, count: [1, 4], place: [on:counter/shelf/kitchen island]}
      - {category: towel, p: 0.62, count: [1, 4], place: [on:counter/stove, wall_mounted]}
      - {category: book, p: 0.23, count: [1, 4], place: [on:counter/shelf]}
      - {category: wall cabinet, p: 0.85, count: [1, 3], place: [wall_mounted]}
      - {category: range hood, p: 0.62, place: [wall_mounted]}
      - {category: spice rack, p: 0.31, place: [wall_mounted]}
      - {category: clock, p: 0.7, place: [wall_mounted]}
      - {category: calendar, p: 0.31, place: [wall_mounted]}
      - {category: picture, p: 0.39, place: [wall_mounted]}
      - {category: tv, p: 0.16, place: [wall_mounted]}
      - {category: curtain, p: 0.31, place: [wall_mounted]}
      - {category: radiator, p: 0.47, place: [wall_mounted]}
  living room:
    items:
      - {category: sofa, p: 1.0, place: [against_wall, along_wall]}
      - {category: coffee table, p: 0.85, place: [beside:sofa, centre], gap: [0.35, 0.5]}
      - {category: tv stand, p: 0.75, place: [against_wall]}
      - {category: armchair, p: 0.6, count: [1, 2], place: [beside:coffee table, corner, against_wall], gap: [0.25, 0.45]}
      - {category: side table, p: 0.55, count: [1, 2], place: [beside:sofa/armchair], side: lateral, gap: [0.02, 0.08]}
      - {category: bookshelf, p: 0.4, place: [against_wall]}
      - {category: shelf, p: 0.35, place: [against_wall]}
      - {category: sideboard, p: 0.2, place: [against_wall]}
      - {category: display cabinet, p: 0.15, place: [against_wall]}
      - {category: cabinet, p: 0.25, place: [against_wall]}
      - {category: fireplace, p: 0.2, place: [against_wall]}
      - {category: piano, p: 0.1, place: [against_wall]}
      - {category: ottoman, p: 0.25, place: [beside:armchair/sofa, corner]}
      - {category: chair, p: 0.35, place: [corner, against_wall]}
      - {category: floor lamp, p: 0.55, place: [corner, beside:sofa/armchair]}
      - {category: plant, p: 0.7, count: [1, 3], place: [corner, beside:sofa/tv stand/bookshelf/sideboard]}
      - {category: speaker, p: 0.3, count: [1, 2], place: [corner, beside:tv stand]}
      - {category: guitar, p: 0.08, place: [corner]}
      - {category: fan, p: 0.1, place: [corner]}
      - {category: trash can, p: 0.15, place: [corner]}
      - {category: toy, p: 0.15, place: [beside:sofa/armchair, corner]}
      - {category: basket, p: 0.25, place: [beside:sofa/armchair/shelf, corner]}
      - {category: box, p: 0.15, place: [beside:sofa/shelf/bookshelf, corner]}
      - {category: rug, p: 0.65, place: [centre]}
      - {category: tv, p: 1.0, count: [1, 4], place: [on:tv stand, wall_mounted]}
      - {category: game console, p: 0.39, count: [1, 4], place: [on:tv stand]}
      - {category: router, p: 0.31, count: [1, 4], place: [on:tv stand/shelf/cabinet]}
      - {category: stereo, p: 0.16, count: [1, 4], place: [on:tv stand/shelf/sideboard]}
      - {category: table lamp, p: 0.78, count: [1, 5], place: [on:side table/sideboard/shelf/cabinet]}
      - {category: remote control, p: 0.85, count: [1, 5], place: [on:coffee table/sofa/tv stand/side table]}
      - {category: cushion, p: 1.0, count: [2, 7], place: [on:sofa/armchair]}
      - {category: pillow, p: 0.39, count: [1, 4], place: [on:sofa]}
      - {category: blanket, p: 0.62, count: [1, 4], place: [on:sofa/armchair/ottoman]}
      - {category: book, p: 1.0, count: [1, 7], place: [on:coffee table/bookshelf/shelf/side table]}
      - {category: magazine, p: 0.54, count: [1, 5], place: [on:coffee table/side table/ottoman]}
      - {category: vase, p: 0.7, count: [1, 4], place: [on:coffee table/sideboard/tv stand/shelf]}
      - {category: flower, p: 0.31, count: [1, 4], place: [on:coffee table/sideboard/side table]}
      - {category: candle, p: 0.62, count: [1, 6], place: [on:coffee table/sideboard/shelf/fireplace]}
      - {category: photo frame, p: 0.93, count: [1, 6], place: [on:sideboard/shelf/tv stand/side table/fireplace/bookshelf]}
      - {category: statue, p: 0.39, count: [1, 4], place: [on:shelf/sideboard/fireplace/display cabinet]}
      - {category: decoration, p: 0.54, count: [1, 5], place: [on:shelf/sideboard/tv stand/coffee table]}
      - {category: plant, p: 0.47, count: [1, 4], place: [on:shelf/sideboard/side table]}
      - {category: mug, p: 0.47, count: [1, 4], place: [on:coffee table/side table]}
      - {category: cup, p: 0.23, count: [1, 4], place: [on:coffee table]}
      - {category: drinking glass, p: 0.23, count: [1, 4], place: [on:coffee table/side table]}
      - {category: bowl, p: 0.23, count: [1, 4], place: [on:coffee table/sideboard]}
      - {category: fruit bowl, p: 0.16, count: [1, 4], place: [on:coffee table/sideboard]}
      - {category: tray, p: 0.23, count: [1, 4], place: [on:coffee table/ottoman]}
      - {category: tissue box, p: 0.31, count: [1, 4], place: [on:coffee table/side table]}
      - {category: laptop, p: 0.16, count: [1, 4], place: [on:coffee table/sofa]}
      - {category: picture, p: 1.0, count: [1, 4], place: [wall_mounted]}
      - {category: clock, p: 0.47, place: [wall_mounted]}
      - {category: mirror, p: 0.31, place: [wall_mounted]}
      - {category: curtain, p: 0.78, count: [1, 2], place: [wall_mounted]}
      - {category: blind, p: 0.23, place: [wall_mounted]}
      - {category: wall lamp, p: 0.31, count: [1, 2], place: [wall_mounted]}
      - {category: radiator, p: 0.7, place: [wall_mounted]}
      - {category: air conditioner, p: 0.31, place: [wall_mounted]}
  dining room:
    items:
      - {category: dining table, p: 1.0, place: [centre]}
      - {category: chair, p: 1.0, count: [2, 6], place: [beside:dining table], gap: [0.0, 0.08]}
      - {category: sideboard, p: 0.55, place: [against_wall]}
      - {category: display cabinet, p: 0.25, place: [against_wall]}
      - {category: cabinet, p: 0.25, place: [against_wall]}
      - {category: shelf, p: 0.2, place: [against_wall]}
      - {category: high chair, p: 0.08, place: [beside:dining table, corner]}
      - {category: plant, p: 0.55, count: [1, 2], place: [corner]}
      - {category: floor lamp, p: 0.2, place: [corner]}
      - {category: rug, p: 0.35, place: [centre]}
      - {category: table lamp, p: 0.4, count: [1, 4], place: [on:sideboard/cabinet]}
      - {category: vase, p: 0.71, count: [1, 4], place: [on:dining table/sideboard]}
      - {category: flower, p: 0.4, count: [1, 4], place: [on:dining table/sideboard]}
      - {category: fruit bowl, p: 0.62, count: [1, 4], place: [on:dining table/sideboard]}
      - {category: plate, p: 0.78, count: [2, 9], place: [on:dining table]}
      - {category: placemat, p: 0.47, count: [2, 7], place: [on:dining table]}
      - {category: bowl, p: 0.47, count: [1, 5], place: [on:dining table/sideboard]}
      - {category: cup, p: 0.47, count: [1, 5], place: [on:dining table]}
      - {category: mug, p: 0.31, count: [1, 4], place: [on:dining table]}
      - {category: drinking glass, p: 0.71, count: [1, 7], place: [on:dining table/sideboard]}
      - {category: bottle, p: 0.47, count: [1, 4], place: [on:dining table/sideboard]}
      - {category: wine bottle, p: 0.4, count: [1, 4], place: [on:dining table/sideboard/display cabinet]}
      - {category: jug, p: 0.31, count: [1, 4], place: [on:dining table/sideboard]}
      - {category: teapot, p: 0.16, count: [1, 4], place: [on:dining table/sideboard]}
      - {category: candle, p: 0.62, count: [1, 6], place: [on:dining table/sideboard]}
      - {category: tray, p: 0.24, count: [1, 4], place: [on:sideboard/dining table]}
      - {category: photo frame, p: 0.54, count: [1, 5], place: [on:sideboard/shelf/cabinet]}
      - {category: statue, p: 0.24, count: [1, 4], place: [on:sideboard/display cabinet]}
      - {category: decoration, p: 0.4, count: [1, 4], place: [on:sideboard/shelf]}
      - {category: picture, p: 1.0, count: [1, 3], place: [wall_mounted]}
      - {category: clock, p: 0.47, place: [wall_mounted]}
      - {category: mirror, p: 0.4, place: [wall_mounted]}
      - {category: curtain, p: 0.71, count: [1, 2], place: [wall_mounted]}
      - {category: wall lamp, p: 0.24, count: [1, 2], place: [wall_mounted]}
      - {category: radiator, p: 0.62, place: [wall_mounted]}
  office:
    items:
      - {category: desk, p: 1.0, place: [against_wall]}
      - {category: office chair, p: 1.0, place: [beside:desk], gap: [0.0, 0.1]}
      - {category: bookshelf, p: 0.6, place: [against_wall]}
      - {category: filing cabinet, p: 0.5, place: [against_wall, beside:desk]}
      - {category: shelf, p: 0.35, place: [against_wall]}
      - {category: cabinet, p: 0.2, place: [against_wall]}
      - {category: armchair, p: 0.15, place: [corner]}
      - {category: chair, p: 0.3, place: [corner, against_wall]}
      - {category: trash can, p: 0.7, place: [beside:desk, corner]}
      - {category: plant, p: 0.45, place: [corner]}
      - {category: floor lamp, p: 0.2, place: [corner]}
      - {category: fan, p: 0.15, place: [corner]}
      - {category: heater, p: 0.1, place: [against_wall]}
      - {category: box, p: 0.35, place: [beside:desk/bookshelf/shelf, corner]}
      - {category: storage bin, p: 0.2, place: [corner, beside:shelf]}
      - {category: backpack, p: 0.2, place: [beside:desk, corner]}
      - {category: rug, p: 0.3, place: [centre]}
      - {category: computer, p: 0.86, count: [1, 3], place: [on:desk]}
      - {category: laptop, p: 0.57, count: [1, 3], place: [on:desk]}
      - {category: monitor, p: 1.0, count: [1, 4], place: [on:desk]}
      - {category: keyboard, p: 0.93, count: [1, 3], place: [on:desk]}
      - {category: computer mouse, p: 0.86, count: [1, 3], place: [on:desk]}
      - {category: printer, p: 0.57, count: [1, 3], place: [on:desk/filing cabinet/cabinet/shelf]}
      - {category: desk lamp, p: 0.86, count: [1, 3], place: [on:desk/shelf]}
      - {category: book, p: 1.0, count: [2, 8], place: [on:desk/bookshelf/shelf/filing cabinet]}
      - {category: paper stack, p: 0.86, count: [1, 5], place: [on:desk/filing cabinet/shelf/cabinet]}
      - {category: folder, p: 0.64, count: [1, 5], place: [on:desk/shelf/bookshelf/filing cabinet]}
      - {category: pen holder, p: 0.71, count: [1, 3], place: [on:desk]}
      - {category: mug, p: 0.71, count: [1, 3], place: [on:desk]}
      - {category: cup, p: 0.22, place: [on:desk]}
      - {category: water bottle, p: 0.29, place: [on:desk]}
      - {category: telephone, p: 0.29, place: [on:desk]}
      - {category: headphones, p: 0.29, place: [on:desk]}
      - {category: router, p: 0.29, place: [on:desk/shelf]}
      - {category: speaker, p: 0.22, place: [on:desk/shelf]}
      - {category: photo frame, p: 0.57, count: [1, 4], place: [on:desk/shelf/bookshelf]}
      - {category: globe, p: 0.14, place: [on:shelf/desk/bookshelf]}
      - {category: trophy, p: 0.14, place: [on:shelf/bookshelf]}
      - {category: plant, p: 0.44, place: [on:desk/shelf]}
      - {category: tissue box, p: 0.22, place: [on:desk]}
      - {category: picture, p: 0.71, count: [1, 2], place: [wall_mounted]}
      - {category: clock, p: 0.51, place: [wall_mounted]}
      - {category: whiteboard, p: 0.29, place: [wall_mounted]}
      - {category: bulletin board, p: 0.36, place: [wall_mounted]}
      - {category: calendar, p: 0.44, place: [wall_mounted]}
      - {category: curtain, p: 0.51, place: [wall_mounted]}
      - {category: blind, p: 0.36, place: [wall_mounted]}
      - {category: radiator, p: 0.57, place: [wall_mounted]}
  hallway:
    items:
      - {category: shoe rack, p: 0.6, place: [against_wall]}
      - {category: shoe cabinet, p: 0.25, place: [against_wall]}
      - {category: coat rack, p: 0.5, place: [corner]}
      - {category: bench, p: 0.35, place: [against_wall]}
      - {category: console table, p: 0.3, place: [against_wall]}
      - {category: cabinet, p: 0.25, place: [against_wall]}
      - {category: shelf, p: 0.2, place: [against_wall]}
      - {category: plant, p: 0.35, place: [corner, beside:desk/bookshelf/filing cabinet]}
      - {category: umbrella stand, p: 0.25, place: [corner, beside:coat rack/shoe rack]}
      - {category: box, p: 0.1, place: [corner]}
      - {category: shoe, p: 0.7, count: [1, 4], place: [beside:shoe rack/bench/shoe cabinet, corner]}
      - {category: boots, p: 0.3, place: [beside:shoe rack/bench/coat rack, corner]}
      - {category: bag, p: 0.3, place: [beside:bench/console table, corner]}
      - {category: backpack, p: 0.2, place: [beside:bench/coat rack, corner]}
      - {category: doormat, p: 0.4, place: [centre]}
      - {category: rug, p: 0.3, place: [centre]}
      - {category: shoe, p: 0.51, count: [1, 5], place: [on:shoe rack/shoe cabinet]}
      - {category: slippers, p: 0.37, place: [on:shoe rack]}
      - {category: hat, p: 0.25, place: [on:shelf/console table/cabinet/bench]}
      - {category: coat, p: 0.25, place: [on:bench]}
      - {category: umbrella, p: 0.19, place: [on:console table/shoe cabinet]}
      - {category: vase, p: 0.25, place: [on:cabinet/shelf/console table]}
      - {category: bowl, p: 0.25, place: [on:console table/cabinet/shoe cabinet]}
      - {category: table lamp, p: 0.32, place: [on:console table/cabinet/shelf]}
      - {category: photo frame, p: 0.37, count: [1, 4], place: [on:console table/cabinet/shelf/shoe cabinet]}
      - {category: plant, p: 0.25, place: [on:console table/cabinet/shelf]}
      - {category: basket, p: 0.25, place: [on:shelf/shoe cabinet/console table]}
      - {category: picture, p: 0.83, count: [1, 3], place: [wall_mounted]}
      - {category: mirror, p: 0.57, place: [wall_mounted]}
      - {category: clock, p: 0.25, place: [wall_mounted]}
      - {category: key holder, p: 0.37, place: [wall_mounted]}
      - {category: wall lamp, p: 0.25, count: [1, 2], place: [wall_mounted]}
      - {category: radiator, p: 0.44, place: [wall_mounted]}
  laundry room:
    items:
      - {category: washing machine, p: 1.0, place: [against_wall]}
      - {category: dryer, p: 0.7, place: [against_wall]}
      - {category: laundry basket, p: 0.85, count: [1, 2], place: [corner, against_wall]}
      - {category: ironing board, p: 0.4, place: [against_wall]}
      - {category: shelf, p: 0.55, place: [against_wall]}
      - {category: cabinet, p: 0.4, place: [against_wall]}
      - {category: sink, p: 0.3, place: [against_wall]}
      - {category: drying rack, p: 0.3, place: [against_wall, centre]}
      - {category: trash can, p: 0.25, place: [corner]}
      - {category: vacuum cleaner, p: 0.35, place: [corner]}
      - {category: mop, p: 0.25, place: [corner]}
      - {category: bucket, p: 0.3, place: [corner, beside:washing machine/sink]}
      - {category: box, p: 0.3, place: [corner]}
      - {category: storage bin, p: 0.25, place: [corner, beside:shelf]}
      - {category: towel, p: 0.57, count: [1, 3], place: [on:dryer/washing machine/shelf, wall_mounted]}
      - {category: detergent, p: 0.86, count: [1, 3], place: [on:washing machine/dryer/shelf/cabinet]}
      - {category: bottle, p: 0.52, count: [1, 3], place: [on:washing machine/dryer/shelf]}
      - {category: clothes, p: 0.57, count: [1, 4], place: [on:dryer/washing machine/laundry basket/ironing board]}
      - {category: iron, p: 0.4, place: [on:ironing board/shelf]}
      - {category: basket, p: 0.29, place: [on:shelf/dryer]}
      - {category: soap dispenser, p: 0.17, place: [on:sink]}
      - {category: wall cabinet, p: 0.34, place: [wall_mounted]}
      - {category: radiator, p: 0.34, place: [wall_mounted]}
  closet:
    items:
      - {category: shelf, p: 0.9, count: [1, 2], place: [against_wall]}
      - {category: wardrobe, p: 0.4, place: [against_wall]}
      - {category: shoe rack, p: 0.5, place: [against_wall]}
      - {category: dresser, p: 0.2, place: [against_wall]}
      - {category: cabinet, p: 0.3, place: [against_wall]}
      - {category: coat rack, p: 0.2, place: [corner]}
      - {category: laundry basket, p: 0.3, place: [corner]}
      - {category: vacuum cleaner, p: 0.2, place: [corner]}
      - {category: box, p: 0.7, count: [1, 3], place: [corner, beside:shelf/wardrobe]}
      - {category: storage bin, p: 0.35, count: [1, 2], place: [corner, beside:shelf/wardrobe]}
      - {category: suitcase, p: 0.35, place: [corner, beside:shelf/wardrobe]}
      - {category: shoe, p: 0.5, count: [1, 4], place: [beside:shoe rack/shelf, corner]}
      - {category: boots, p: 0.25, place: [beside:shoe rack/shelf, corner]}
      - {category: bicycle, p: 0.05, place: [against_wall]}
      - {category: box, p: 0.46, count: [1, 3], place: [on:shelf/cabinet/wardrobe]}
      - {category: storage bin, p: 0.34, place: [on:shelf/cabinet]}
      - {category: clothes, p: 0.69, count: [1, 4], place: [on:shelf/dresser/cabinet]}
      - {category: blanket, p: 0.34, place: [on:shelf/cabinet]}
      - {category: hat, p: 0.29, place: [on:shelf/dresser]}
      - {category: bag, p: 0.4, count: [1, 3], place: [on:shelf/dresser/cabinet, corner]}
      - {category: shoe, p: 0.34, count: [1, 4], place: [on:shoe rack/shelf]}
      - {category: basket, p: 0.29, place: [on:shelf/dresser]}
      - {category: mirror, p: 0.4, place: [wall_mounted]}
  nursery:
    items:
      - {category: crib, p: 1.0, place: [against_wall, along_wall]}
      - {category: dresser, p: 0.5, place: [against_wall]}
      - {category: changing table, p: 0.4, place: [against_wall]}
      - {category: toy chest, p: 0.6, place: [against_wall]}
      - {category: rocking chair, p: 0.3, place: [corner]}
      - {category: armchair, p: 0.25, place: [corner]}
      - {category: shelf, p: 0.45, place: [against_wall]}
      - {category: bookshelf, p: 0.15, place: [against_wall]}
      - {category: nightstand, p: 0.2, place: [beside:crib, against_wall]}
      - {category: laundry basket, p: 0.3, place: [corner]}
      - {category: trash can, p: 0.25, place: [corner]}
      - {category: stroller, p: 0.15, place: [corner, against_wall]}
      - {category: box, p: 0.3, place: [beside:crib/dresser, corner]}
      - {category: basket, p: 0.3, place: [beside:crib/dresser/changing table, corner]}
      - {category: toy, p: 0.9, count: [1, 3], place: [beside:crib/toy chest/armchair, corner, centre]}
      - {category: ball, p: 0.25, place: [corner, centre]}
      - {category: floor lamp, p: 0.15, place: [corner]}
      - {category: plant, p: 0.2, place: [corner]}
      - {category: play mat, p: 0.35, place: [centre]}
      - {category: rug, p: 0.4, place: [centre]}
      - {category: stuffed animal, p: 1.0, count: [1, 6], place: [on:crib/shelf/toy chest/armchair/rocking chair/dresser]}
      - {category: doll, p: 0.33, place: [on:shelf/toy chest/dresser]}
      - {category: toy, p: 0.46, place: [on:toy chest/shelf]}
      - {category: toy car, p: 0.26, place: [on:shelf/toy chest]}
      - {category: blanket, p: 0.79, count: [1, 3], place: [on:crib/armchair/rocking chair]}
      - {category: pillow, p: 0.4, place: [on:crib/armchair]}
      - {category: cushion, p: 0.4, place: [on:armchair/rocking chair]}
      - {category: table lamp, p: 0.53, count: [1, 2], place: [on:dresser/nightstand/shelf/changing table]}
      - {category: book, p: 0.73, count: [1, 6], place: [on:shelf/dresser/nightstand/bookshelf]}
      - {category: tissue box, p: 0.4, place: [on:changing table/dresser]}
      - {category: toiletry, p: 0.46, count: [1, 4], place: [on:changing table/dresser]}
      - {category: basket, p: 0.26, place: [on:changing table/shelf]}
      - {category: photo frame, p: 0.4, place: [on:dresser/shelf]}
      - {category: water bottle, p: 0.2, place: [on:nightstand/dresser]}
      - {category: picture, p: 0.86, count: [1, 3], place: [wall_mounted]}
      - {category: poster, p: 0.26, place: [wall_mounted]}
      - {category: clock, p: 0.26, place: [wall_mounted]}
      - {category: curtain, p: 0.59, count: [1, 2], place: [wall_mounted]}
      - {category: radiator, p: 0.46, place: [wall_mounted]}
      - {category: wall lamp, p: 0.2, place: [wall_mounted]}
  gym:
    items:
      - {category: exercise bike, p: 1.0, place: [against_wall, centre]}
      - {category: treadmill, p: 0.7, place: [against_wall]}
      - {category: weights rack, p: 0.7, place: [against_wall]}
      - {category: rowing machine, p: 0.2, place: [against_wall]}
      - {category: bench, p: 0.5, place: [centre, against_wall]}
      - {category: shelf, p: 0.25, place: [against_wall]}
      - {category: speaker, p: 0.3, place: [corner]}
      - {category: fan, p: 0.3, place: [corner]}
      - {category: exercise ball, p: 0.35, place: [corner]}
      - {category: plant, p: 0.2, place: [corner]}
      - {category: trash can, p: 0.2, place: [corner]}
      - {category: bag, p: 0.25, place: [corner, beside:bench]}
      - {category: dumbbell, p: 0.5, count: [1, 2], place: [beside:weights rack/bench]}
      - {category: yoga mat, p: 0.45, place: [centre]}
      - {category: rug, p: 0.2, place: [centre]}
      - {category: dumbbell, p: 0.72, count: [1, 5], place: [on:weights rack/shelf]}
      - {category: towel, p: 0.66, count: [1, 3], place: [on:bench/weights rack/shelf, wall_mounted]}
      - {category: water bottle, p: 0.72, count: [1, 3], place: [on:bench/weights rack/shelf/treadmill]}
      - {category: bottle, p: 0.24, place: [on:shelf]}
      - {category: headphones, p: 0.18, place: [on:shelf/bench]}
      - {category: mirror, p: 0.9, count: [1, 2], place: [wall_mounted]}
      - {category: tv, p: 0.36, place: [wall_mounted]}
      - {category: clock, p: 0.42, place: [wall_mounted]}
      - {category: poster, p: 0.24, place: [wall_mounted]}
      - {category: radiator, p: 0.36, place: [wall_mounted]}
      - {category: air conditioner, p: 0.24, place: [wall_mounted]}
  playroom:
    items:
      - {category: toy chest, p: 1.0, place: [against_wall]}
      - {category: toy, p: 1.0, count: [1, 4], place: [beside:toy chest/shelf, corner, centre]}
      - {category: shelf, p: 0.6, place: [against_wall]}
      - {category: desk, p: 0.25, place: [against_wall]}
      - {category: chair, p: 0.45, count: [1, 2], place: [beside:desk, corner]}
      - {category: bench, p: 0.2, place: [against_wall]}
      - {category: piano, p: 0.12, place: [against_wall]}
      - {category: stool, p: 0.2, place: [corner, beside:piano]}
      - {category: bean bag, p: 0.35, place: [corner]}
      - {category: box, p: 0.45, place: [corner, beside:shelf/toy chest]}
      - {category: storage bin, p: 0.4, count: [1, 2], place: [corner, beside:shelf/toy chest]}
      - {category: ball, p: 0.4, count: [1, 2], place: [corner, centre]}
      - {category: toy car, p: 0.3, place: [beside:toy chest/shelf, centre]}
      - {category: speaker, p: 0.2, place: [corner]}
      - {category: floor lamp, p: 0.2, place: [corner]}
      - {category: guitar, p: 0.08, place: [corner]}
      - {category: play mat, p: 0.3, place: [centre]}
      - {category: rug, p: 0.55, place: [centre]}
      - {category: stuffed animal, p: 1.0, count: [1, 6], place: [on:shelf/toy chest/bench/bean bag]}
      - {category: doll, p: 0.5, count: [1, 4], place: [on:shelf/toy chest/desk]}
      - {category: board game, p: 0.65, count: [1, 5], place: [on:shelf/desk/toy chest]}
      - {category: toy, p: 0.58, count: [1, 4], place: [on:shelf/toy chest/desk]}
      - {category: book, p: 0.72, count: [1, 6], place: [on:shelf/desk]}
      - {category: basket, p: 0.43, place: [on:shelf]}
      - {category: cushion, p: 0.5, count: [1, 4], place: [on:bench/bean bag]}
      - {category: table lamp, p: 0.29, place: [on:desk/shelf]}
      - {category: game console, p: 0.22, place: [on:shelf]}
      - {category: picture, p: 0.79, count: [1, 2], place: [wall_mounted]}
      - {category: poster, p: 0.5, count: [1, 2], place: [wall_mounted]}
      - {category: whiteboard, p: 0.29, place: [wall_mounted]}
      - {category: tv, p: 0.43, place: [wall_mounted]}
      - {category: clock, p: 0.29, place: [wall_mounted]}
      - {category: curtain, p: 0.58, place: [wall_mounted]}
      - {category: radiator, p: 0.43, place: [wall_mounted]}
  library:
    items:
      - {category: bookshelf, p: 1.0, count: [2, 4], place: [against_wall]}
      - {category: armchair, p: 0.7, count: [1, 2], place: [corner, centre]}
      - {category: coffee table, p: 0.4, place: [beside:armchair, centre], gap: [0.25, 0.4]}
      - {category: side table, p: 0.4, place: [beside:armchair/sofa], side: lateral}
      - {category: desk, p: 0.35, place: [against_wall]}
      - {category: chair, p: 0.35, place: [beside:desk, corner]}
      - {category: sofa, p: 0.2, place: [against_wall]}
      - {category: ottoman, p: 0.2, place: [beside:armchair, corner]}
      - {category: piano, p: 0.15, place: [against_wall]}
      - {category: plant, p: 0.35, place: [corner]}
      - {category: floor lamp, p: 0.45, place: [corner, beside:armchair]}
      - {category: rug, p: 0.55, place: [centre]}
      - {category: table lamp, p: 0.62, count: [1, 5], place: [on:side table/coffee table]}
      - {category: desk lamp, p: 0.62, count: [1, 5], place: [on:desk]}
      - {category: book, p: 1.0, count: [3, 14], place: [on:bookshelf/coffee table/desk/side table]}
      - {category: magazine, p: 0.47, count: [1, 6], place: [on:coffee table/side table/ottoman]}
      - {category: paper stack, p: 0.31, count: [1, 5], place: [on:desk]}
      - {category: mug, p: 0.4, count: [1, 5], place: [on:coffee table/desk/side table]}
      - {category: cushion, p: 0.71, count: [1, 6], place: [on:armchair/sofa]}
      - {category: blanket, p: 0.4, count: [1, 5], place: [on:armchair/sofa]}
      - {category: globe, p: 0.31, count: [1, 5], place: [on:desk/bookshelf/side table]}
      - {category: statue, p: 0.4, count: [1, 5], place: [on:bookshelf/desk]}
      - {category: vase, p: 0.31, count: [1, 5], place: [on:bookshelf/coffee table]}
      - {category: candle, p: 0.31, count: [1, 5], place: [on:coffee table/side table]}
      - {category: photo frame, p: 0.54, count: [1, 6], place: [on:bookshelf/desk/side table]}
      - {category: clock, p: 0.47, place: [wall_mounted]}
      - {category: picture, p: 0.78, count: [1, 2], place: [wall_mounted]}
      - {category: curtain, p: 0.62, place: [wall_mounted]}
      - {category: wall lamp, p: 0.4, count: [1, 2], place: [wall_mounted]}
      - {category: radiator, p: 0.54, place: [wall_mounted]}
  garage:
    items:
      - {category: tool cabinet, p: 0.8, place: [against_wall]}
      - {category: workbench, p: 0.5, place: [against_wall]}
      - {category: bicycle, p: 0.7, count: [1, 2], place: [against_wall]}
      - {category: shelf, p: 0.7, count: [1, 2], place: [against_wall]}
      - {category: cabinet, p: 0.3, place: [against_wall]}
      - {category: ladder, p: 0.3, place: [against_wall]}
      - {category: lawn mower, p: 0.25, place: [corner, against_wall]}
      - {category: trash can, p: 0.55, count: [1, 2], place: [corner]}
      - {category: box, p: 0.75, count: [1, 4], place: [corner, beside:shelf/tool cabinet]}
      - {category: storage bin, p: 0.45, count: [1, 3], place: [corner, beside:shelf/workbench]}
      - {category: tire, p: 0.25, count: [1, 2], place: [corner]}
      - {category: bucket, p: 0.3, place: [corner, beside:shelf]}
      - {category: vacuum cleaner, p: 0.15, place: [corner]}
      - {category: toolbox, p: 0.55, count: [1, 3], place: [on:workbench/shelf/tool cabinet]}
      - {category: paint can, p: 0.44, count: [1, 4], place: [on:shelf/workbench]}
      - {category: bottle, p: 0.39, count: [1, 3], place: [on:tool cabinet/shelf/workbench]}
      - {category: box, p: 0.39, count: [1, 3], place: [on:shelf/cabinet]}
      - {category: tin can, p: 0.22, place: [on:shelf/workbench]}
      - {category: clock, p: 0.17, place: [wall_mounted]}
