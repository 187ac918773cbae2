# Room-indicativeness of object categories for the simulated VLM / scene encoder / image-text
# scorer: category -> {room type: weight}.  A weight says how strongly seeing the object says
# "this is a <room type>" (3 = defining, e.g. a bed or a toilet; 1 = suggestive; 0.3 = weak,
# e.g. a chair).  Rows, normalised, also say where a category typically occurs (image-text
# co-occurrence).  Categories not listed (picture, rug, door, ...) carry no room evidence.
# Fixed from common sense about houses before any tree was compared; validated on load.
indicativeness:
  bed: {bedroom: 3.0, nursery: 0.5}
  nightstand: {bedroom: 2.0}
  dresser: {bedroom: 1.5, nursery: 0.5, closet: 0.3}
  wardrobe: {bedroom: 1.5, closet: 1.0}
  crib: {nursery: 3.0}
  toilet: {bathroom: 3.0}
  sink: {bathroom: 1.5, kitchen: 1.0, laundry room: 0.3}
  bathtub: {bathroom: 3.0}
  shower: {bathroom: 3.0}
  towel: {bathroom: 1.5, gym: 0.3}
  mirror: {bathroom: 0.8, bedroom: 0.4, hallway: 0.3}
  stove: {kitchen: 3.0}
  refrigerator: {kitchen: 3.0}
  microwave: {kitchen: 2.0}
  dishwasher: {kitchen: 2.0}
  counter: {kitchen: 2.0, bathroom: 0.3}
  kitchen island: {kitchen: 2.5}
  kettle: {kitchen: 1.5}
  fruit bowl: {kitchen: 0.8, dining room: 0.8}
  sofa: {living room: 2.5, playroom: 0.3, library: 0.3}
  armchair: {living room: 1.5, library: 0.8, bedroom: 0.2}
  coffee table: {living room: 2.0}
  tv: {living room: 1.5, bedroom: 0.3, playroom: 0.3}
  tv stand: {living room: 1.8}
  fireplace: {living room: 2.0, library: 0.5}
  speaker: {living room: 0.8, playroom: 0.3}
  piano: {living room: 1.0, library: 0.5}
  dining table: {dining room: 3.0, kitchen: 0.5}
  chair: {dining room: 0.5, office: 0.3, kitchen: 0.3}
  sideboard: {dining room: 1.5, living room: 0.3}
  desk: {office: 2.5, bedroom: 0.3, library: 0.3}
  office chair: {office: 2.0}
  computer: {office: 2.0}
  printer: {office: 1.5}
  filing cabinet: {office: 2.0}
  bookshelf: {library: 2.0, office: 1.0, living room: 0.3}
  shelf: {closet: 0.4, garage: 0.4, office: 0.3, laundry room: 0.3}
  book: {library: 1.5, office: 0.5}
  washing machine: {laundry room: 3.0}
  dryer: {laundry room: 3.0}
  laundry basket: {laundry room: 1.5, bedroom: 0.3, closet: 0.3}
  ironing board: {laundry room: 2.0}
  shoe rack: {hallway: 1.5, closet: 1.0}
  coat rack: {hallway: 2.0, closet: 0.5}
  bench: {hallway: 1.0, gym: 0.3}
  toy: {playroom: 2.0, nursery: 1.5}
  toy chest: {playroom: 2.0, nursery: 1.0}
  treadmill: {gym: 3.0}
  exercise bike: {gym: 3.0}
  weights rack: {gym: 3.0}
  bicycle: {garage: 2.0, hallway: 0.3}
  tool cabinet: {garage: 3.0}
  box: {garage: 0.8, closet: 0.8}
  stool: {kitchen: 0.8}
  pillow: {bedroom: 0.6, living room: 0.6}
  lamp: {bedroom: 0.3, living room: 0.3, office: 0.3, library: 0.3}
  plant: {living room: 0.3, hallway: 0.2}
  trash can: {kitchen: 0.4, office: 0.3, bathroom: 0.3}
  cabinet: {kitchen: 0.6, bathroom: 0.3, garage: 0.3}
  cup: {kitchen: 0.4, dining room: 0.3}
  mug: {kitchen: 0.4, office: 0.2}
  bowl: {kitchen: 0.5, dining room: 0.3}
  bottle: {kitchen: 0.4}
  vase: {living room: 0.3, dining room: 0.3}
  clock: {living room: 0.2, kitchen: 0.2}
