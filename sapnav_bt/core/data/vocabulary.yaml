# The package vocabulary. Canonical names are the keys; synonyms map onto them.
room_types:
  bedroom: {synonyms: [bed room, guest room, master bedroom]}
  bathroom: {synonyms: [bath room, restroom, washroom, toilet room]}
  kitchen: {synonyms: [kitchenette]}
  living room: {synonyms: [lounge, family room, sitting room]}
  dining room: {synonyms: [dining area, dining]}
  office: {synonyms: [study, home office, workroom]}
  hallway: {synonyms: [hall, corridor, entryway]}
  laundry room: {synonyms: [laundry, utility room]}
  closet: {synonyms: [walk in closet, wardrobe room, storage room]}
  nursery: {synonyms: [baby room, kids room]}
  gym: {synonyms: [exercise room, workout room, fitness room]}
  playroom: {synonyms: [play room, game room]}
  library: {synonyms: [reading room]}
  garage: {synonyms: []}
categories:
  bed: {synonyms: []}
  nightstand: {synonyms: [night stand, bedside table]}
  dresser: {synonyms: [chest of drawers]}
  wardrobe: {synonyms: [armoire]}
  crib: {synonyms: [cot, baby bed]}
  toilet: {synonyms: [wc]}
  sink: {synonyms: [basin, washbasin]}
  bathtub: {synonyms: [tub, bath]}
  shower: {synonyms: [shower stall]}
  towel: {synonyms: []}
  mirror: {synonyms: []}
  stove: {synonyms: [cooker, range, oven]}
  refrigerator: {synonyms: [fridge]}
  microwave: {synonyms: []}
  dishwasher: {synonyms: []}
  counter: {synonyms: [countertop, kitchen counter]}
  kitchen island: {synonyms: [island]}
  sofa: {synonyms: [couch, settee]}
  armchair: {synonyms: [arm chair, easy chair]}
  coffee table: {synonyms: []}
  tv: {synonyms: [television, tv set, monitor screen]}
  tv stand: {synonyms: [tv cabinet, media console]}
  fireplace: {synonyms: []}
  dining table: {synonyms: []}
  chair: {synonyms: [dining chair, seat]}
  sideboard: {synonyms: [buffet]}
  desk: {synonyms: [writing desk, computer desk]}
  office chair: {synonyms: [desk chair, swivel chair]}
  computer: {synonyms: [laptop, pc]}
  bookshelf: {synonyms: [bookcase]}
  shelf: {synonyms: [shelves, shelving unit]}
  filing cabinet: {synonyms: [file cabinet]}
  washing machine: {synonyms: [washer]}
  dryer: {synonyms: [tumble dryer, clothes dryer]}
  laundry basket: {synonyms: [hamper]}
  ironing board: {synonyms: []}
  shoe rack: {synonyms: []}
  coat rack: {synonyms: [coat stand]}
  bench: {synonyms: []}
  lamp: {synonyms: [floor lamp, table lamp, light]}
  plant: {synonyms: [potted plant, houseplant, flower pot]}
  picture: {synonyms: [painting, photo, frame, artwork]}
  trash can: {synonyms: [bin, garbage can, wastebasket]}
  cabinet: {synonyms: [cupboard]}
  rug: {synonyms: [carpet, mat]}
  clock: {synonyms: []}
  vase: {synonyms: []}
  bottle: {synonyms: []}
  cup: {synonyms: []}
  mug: {synonyms: []}
  bowl: {synonyms: []}
  book: {synonyms: []}
  box: {synonyms: [cardboard box]}
  pillow: {synonyms: [cushion]}
  toy: {synonyms: [teddy bear, stuffed animal]}
  toy chest: {synonyms: [toy box]}
  treadmill: {synonyms: []}
  exercise bike: {synonyms: [stationary bike]}
  weights rack: {synonyms: [dumbbell rack]}
  stool: {synonyms: [bar stool]}
  piano: {synonyms: []}
  printer: {synonyms: []}
  bicycle: {synonyms: [bike]}
  tool cabinet: {synonyms: [workbench]}
  kettle: {synonyms: []}
  fruit bowl: {synonyms: []}
  speaker: {synonyms: [loudspeaker]}
  door: {synonyms: [doorway, doorframe]}
  # house structure
  window: {synonyms: [windowpane, window pane]}
confusable:
  - [armchair, sofa, chair]
  - [chair, office chair, stool]
  - [cup, mug, bowl]
  - [bowl, fruit bowl]
  - [cabinet, dresser, nightstand]
  - [cabinet, sideboard, tv stand]
  - [cabinet, filing cabinet, tool cabinet]
  - [bookshelf, shelf]
  - [desk, dining table, coffee table]
  - [washing machine, dryer, dishwasher]
  - [bottle, vase]
  - [picture, mirror, tv]
  - [bed, crib]
  - [toy chest, box]
  - [laundry basket, trash can]
  - [coat rack, lamp]
  - [bathtub, shower]
  - [counter, kitchen island]
  - [wardrobe, cabinet]
colours:
  red: [196, 48, 43]
  blue: [44, 86, 190]
  green: [58, 150, 70]
  yellow: [226, 196, 52]
  white: [236, 236, 232]
  black: [34, 34, 36]
  grey: [132, 134, 138]
  brown: [120, 78, 44]
  beige: [214, 196, 160]
  orange: [226, 124, 40]
  pink: [226, 140, 170]
  purple: [120, 64, 150]
materials: [wood, metal, plastic, glass, fabric, leather, ceramic, stone, wicker]
sizes: [small, medium, large]
shapes: [round, square, rectangular, tall, low]
