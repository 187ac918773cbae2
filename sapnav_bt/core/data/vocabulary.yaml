# The package vocabulary. Canonical names are the keys; synonyms map onto them.
# categories: 227 household object categories (the commonest of HM3D's and LangMap's), grouped
#   by where they are usually found. `is_a: {broader: weight}` places a category under broader
#   ones ("side table" is a "table"); the weight, in (0, 1], says how readily a person calls the
#   narrower thing by the broader name (a side table plainly a table, 0.9; a nightstand less so,
#   0.5; a kitchen island hardly, 0.3). A name is either a category or a synonym of one, never
#   both; no synonym carries an attribute word ("wicker basket" is a basket, material wicker).
#   The broader categories (table, seat, rack, heater, decoration) come after the kinds; door
#   and window, structure rather than furniture, at the end.
# confusable: groups of look-alikes a detector mixes up (a cushion for a pillow, a radiator for
#   a heater), beyond what the hierarchy says.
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
  # -- bedroom ----------------------------------------------------------------------------
  bed: {synonyms: [double bed, single bed]}
  bunk bed: {synonyms: [bunk beds], is_a: {bed: 0.9}}
  sofa bed: {synonyms: [futon, daybed], is_a: {sofa: 0.6, bed: 0.6}}
  mattress: {synonyms: [], is_a: {bed: 0.3}}
  nightstand: {synonyms: [night stand, bedside table, night table], is_a: {table: 0.5}}
  dresser: {synonyms: [chest of drawers], is_a: {cabinet: 0.4}}
  wardrobe: {synonyms: [armoire], is_a: {cabinet: 0.5}}
  crib: {synonyms: [cot, baby bed], is_a: {bed: 0.5}}
  dressing table: {synonyms: [vanity table, makeup table], is_a: {table: 0.7}}
  blanket: {synonyms: [throw blanket, quilt, duvet, comforter, bedspread]}
  pillow: {synonyms: [bed pillow]}
  cushion: {synonyms: [throw pillow, sofa cushion, couch cushion, seat cushion, scatter cushion], is_a: {pillow: 0.7}}
  curtain: {synonyms: [curtains, drape, drapes, window curtain]}
  blind: {synonyms: [blinds, window blind, window blinds, roller blind, venetian blind, window shade]}
  clothes: {synonyms: [clothing, clothes pile, pile of clothes, garment, shirt, sweater]}
  clothes hanger: {synonyms: [hanger, coat hanger]}
  shoe: {synonyms: [shoes, pair of shoes, sneaker, sneakers]}
  boots: {synonyms: [boot, pair of boots], is_a: {shoe: 0.8}}
  slippers: {synonyms: [slipper, house slippers], is_a: {shoe: 0.7}}
  bag: {synonyms: [handbag, purse, tote bag, shopping bag]}
  backpack: {synonyms: [rucksack, school bag], is_a: {bag: 0.8}}
  suitcase: {synonyms: [luggage, travel bag], is_a: {bag: 0.6}}
  hat: {synonyms: [cap]}
  jewelry box: {synonyms: [jewellery box], is_a: {box: 0.6}}
  alarm clock: {synonyms: [bedside clock], is_a: {clock: 0.9}}
  hair dryer: {synonyms: [hairdryer, blow dryer]}
  # -- bathroom ---------------------------------------------------------------------------
  toilet: {synonyms: [wc]}
  sink: {synonyms: [basin, washbasin, wash basin]}
  bathtub: {synonyms: [tub, bath]}
  shower: {synonyms: [shower stall, shower cabin]}
  shower curtain: {synonyms: [], is_a: {curtain: 0.7}}
  shower head: {synonyms: [showerhead]}
  faucet: {synonyms: [tap]}
  towel: {synonyms: [bath towel, hand towel]}
  towel rack: {synonyms: [towel rail, towel bar, towel holder], is_a: {rack: 0.7}}
  mirror: {synonyms: [wall mirror]}
  bathroom cabinet: {synonyms: [medicine cabinet, bathroom cupboard], is_a: {cabinet: 0.9}}
  vanity: {synonyms: [bath vanity, bathroom vanity, vanity cabinet, vanity unit], is_a: {cabinet: 0.6, sink: 0.4}}
  soap dispenser: {synonyms: [soap pump, hand soap]}
  soap: {synonyms: [bar of soap, soap bar]}
  toilet paper: {synonyms: [toilet roll, toilet paper roll, toilet tissue]}
  tissue box: {synonyms: [tissues, box of tissues, kleenex, tissue], is_a: {box: 0.3}}
  toothbrush: {synonyms: [toothbrush holder]}
  toothpaste: {synonyms: []}
  shampoo: {synonyms: [shampoo bottle, conditioner, shower gel], is_a: {bottle: 0.6}}
  toiletry: {synonyms: [toiletries, cosmetics, lotion, perfume], is_a: {bottle: 0.3}}
  toilet brush: {synonyms: []}
  bath mat: {synonyms: [bathmat, shower mat], is_a: {rug: 0.6}}
  bathroom scale: {synonyms: [scale, weighing scale, scales]}
  # -- kitchen ----------------------------------------------------------------------------
  stove: {synonyms: [cooker, range, oven, cooktop, hob]}
  refrigerator: {synonyms: [fridge, freezer]}
  microwave: {synonyms: [microwave oven]}
  dishwasher: {synonyms: []}
  counter: {synonyms: [countertop, kitchen counter, worktop]}
  kitchen island: {synonyms: [island], is_a: {table: 0.3, counter: 0.6}}
  kitchen cabinet: {synonyms: [kitchen cupboard, kitchen cabinets, pantry cabinet], is_a: {cabinet: 0.9}}
  wall cabinet: {synonyms: [wall cupboard, upper cabinet, hanging cabinet], is_a: {cabinet: 0.9}}
  range hood: {synonyms: [extractor hood, cooker hood, exhaust hood, extractor fan]}
  toaster: {synonyms: [toaster oven]}
  coffee machine: {synonyms: [coffee maker, espresso machine, coffee pot]}
  blender: {synonyms: [mixer, food processor]}
  rice cooker: {synonyms: [slow cooker]}
  kettle: {synonyms: [electric kettle, tea kettle]}
  pot: {synonyms: [cooking pot, saucepan, stock pot, stockpot]}
  pan: {synonyms: [frying pan, skillet, wok]}
  plate: {synonyms: [dish, dinner plate, plates]}
  bowl: {synonyms: [cereal bowl, salad bowl]}
  fruit bowl: {synonyms: [bowl of fruit], is_a: {bowl: 0.8}}
  cup: {synonyms: [teacup, tea cup]}
  mug: {synonyms: [coffee mug], is_a: {cup: 0.7}}
  drinking glass: {synonyms: [wine glass, water glass, tumbler], is_a: {cup: 0.4}}
  teapot: {synonyms: [tea pot]}
  jug: {synonyms: [pitcher, carafe]}
  jar: {synonyms: [cookie jar, mason jar, canister]}
  bottle: {synonyms: []}
  wine bottle: {synonyms: [bottle of wine], is_a: {bottle: 0.9}}
  water bottle: {synonyms: [bottle of water], is_a: {bottle: 0.9}}
  tin can: {synonyms: [soda can, food can, tin]}
  cutting board: {synonyms: [chopping board]}
  knife block: {synonyms: [knife holder]}
  utensil holder: {synonyms: [utensil crock, cooking utensils, utensils]}
  cutlery: {synonyms: [silverware, flatware]}
  dish rack: {synonyms: [dish drainer, drying rack for dishes, plate rack], is_a: {rack: 0.7}}
  spice rack: {synonyms: [spices, spice jars], is_a: {rack: 0.7}}
  paper towel: {synonyms: [paper towels, paper towel roll, kitchen roll, paper towel holder]}
  oven mitt: {synonyms: [oven glove, pot holder]}
  tray: {synonyms: [serving tray]}
  tablecloth: {synonyms: [table cloth]}
  placemat: {synonyms: [place mat]}
  fruit: {synonyms: [fruits, apple, apples, banana, bananas]}
  bread: {synonyms: [loaf, bread loaf]}
  wine rack: {synonyms: [wine shelf], is_a: {rack: 0.7}}
  # -- living / dining --------------------------------------------------------------------
  sofa: {synonyms: [couch, settee, sectional, sectional sofa, loveseat, love seat], is_a: {seat: 0.7}}
  armchair: {synonyms: [arm chair, easy chair, accent chair, lounge chair], is_a: {seat: 0.85, chair: 0.7}}
  recliner: {synonyms: [reclining chair, recliner chair], is_a: {armchair: 0.8, seat: 0.8}}
  ottoman: {synonyms: [footstool, foot stool, pouf, pouffe, footrest], is_a: {seat: 0.6}}
  bean bag: {synonyms: [beanbag, bean bag chair], is_a: {seat: 0.6}}
  coffee table: {synonyms: [cocktail table], is_a: {table: 0.9}}
  side table: {synonyms: [end table, lamp table, accent table, occasional table], is_a: {table: 0.9}}
  console table: {synonyms: [hall table, sofa table, entry table], is_a: {table: 0.85}}
  tv: {synonyms: [television, tv set, flat screen, flatscreen tv]}
  tv stand: {synonyms: [tv cabinet, media console, tv unit, entertainment center], is_a: {cabinet: 0.4, table: 0.3}}
  fireplace: {synonyms: [fire place, hearth]}
  dining table: {synonyms: [kitchen table, dinner table], is_a: {table: 0.95}}
  chair: {synonyms: [dining chair, kitchen chair, side chair], is_a: {seat: 0.9}}
  rocking chair: {synonyms: [rocker], is_a: {chair: 0.9, seat: 0.85}}
  high chair: {synonyms: [highchair, baby chair], is_a: {chair: 0.6, seat: 0.5}}
  folding chair: {synonyms: [camping chair], is_a: {chair: 0.9, seat: 0.85}}
  sideboard: {synonyms: [buffet, credenza], is_a: {cabinet: 0.6}}
  display cabinet: {synonyms: [china cabinet, curio cabinet, vitrine, hutch], is_a: {cabinet: 0.85}}
  bookshelf: {synonyms: [bookcase, book shelf], is_a: {shelf: 0.8}}
  shelf: {synonyms: [shelves, shelving unit, shelving]}
  wall shelf: {synonyms: [floating shelf, wall shelves, wall mounted shelf], is_a: {shelf: 0.9}}
  piano: {synonyms: [upright piano, grand piano]}
  guitar: {synonyms: [acoustic guitar, electric guitar]}
  speaker: {synonyms: [loudspeaker, speakers, subwoofer, sound bar, soundbar]}
  stereo: {synonyms: [hi fi, stereo system, record player, turntable, radio]}
  game console: {synonyms: [video game console, console, playstation, xbox]}
  remote control: {synonyms: [remote, tv remote]}
  magazine: {synonyms: [magazines, newspaper, newspapers]}
  book: {synonyms: [novel, books]}
  candle: {synonyms: [candles, candle holder, candlestick, tea light]}
  vase: {synonyms: [flower vase]}
  flower: {synonyms: [flowers, bouquet, bunch of flowers, cut flowers]}
  plant: {synonyms: [potted plant, houseplant, house plant, flower pot, planter, pot plant]}
  picture: {synonyms: [painting, artwork, wall art, canvas]}
  photo frame: {synonyms: [picture frame, photo, photograph, frame, framed photo], is_a: {picture: 0.8}}
  poster: {synonyms: [print, wall poster], is_a: {picture: 0.7}}
  statue: {synonyms: [sculpture, figurine, bust, statuette], is_a: {decoration: 0.7}}
  trophy: {synonyms: [award], is_a: {decoration: 0.5}}
  globe: {synonyms: [world globe]}
  clock: {synonyms: [wall clock]}
  rug: {synonyms: [carpet, mat, area rug, runner]}
  doormat: {synonyms: [door mat, welcome mat], is_a: {rug: 0.6}}
  basket: {synonyms: [storage basket]}
  laundry basket: {synonyms: [hamper, laundry hamper, clothes basket], is_a: {basket: 0.8}}
  box: {synonyms: [cardboard box, carton]}
  storage bin: {synonyms: [storage box, storage container, container], is_a: {box: 0.8}}
  chest: {synonyms: [trunk, storage chest, blanket chest]}
  # -- office -----------------------------------------------------------------------------
  desk: {synonyms: [writing desk, computer desk, work desk], is_a: {table: 0.6}}
  office chair: {synonyms: [desk chair, swivel chair, computer chair], is_a: {chair: 0.85, seat: 0.85}}
  computer: {synonyms: [pc, desktop computer, computer tower]}
  laptop: {synonyms: [notebook computer, laptop computer, macbook], is_a: {computer: 0.8}}
  monitor: {synonyms: [computer monitor, monitor screen, computer screen, screen, display]}
  keyboard: {synonyms: [computer keyboard]}
  computer mouse: {synonyms: [mouse]}
  printer: {synonyms: [scanner, copier]}
  telephone: {synonyms: [phone, landline, cordless phone]}
  router: {synonyms: [wifi router, modem]}
  headphones: {synonyms: [headset]}
  filing cabinet: {synonyms: [file cabinet], is_a: {cabinet: 0.7}}
  paper stack: {synonyms: [stack of papers, pile of papers, papers, paper, documents, paperwork, stack of paper]}
  folder: {synonyms: [binder, file folder, folders]}
  whiteboard: {synonyms: [dry erase board]}
  bulletin board: {synonyms: [notice board, corkboard, cork board, pin board]}
  calendar: {synonyms: [wall calendar]}
  desk lamp: {synonyms: [reading lamp, task lamp], is_a: {lamp: 0.9}}
  pen holder: {synonyms: [pencil cup, pens, pencils, pen cup]}
  # -- laundry / utility ------------------------------------------------------------------
  washing machine: {synonyms: [washer]}
  dryer: {synonyms: [tumble dryer, clothes dryer]}
  ironing board: {synonyms: []}
  iron: {synonyms: [clothes iron, steam iron]}
  drying rack: {synonyms: [clothes horse, clothes drying rack, airer], is_a: {rack: 0.7}}
  detergent: {synonyms: [laundry detergent, washing powder, detergent bottle], is_a: {bottle: 0.5}}
  vacuum cleaner: {synonyms: [vacuum, hoover]}
  broom: {synonyms: [brush, dustpan]}
  mop: {synonyms: [mop bucket]}
  bucket: {synonyms: [pail]}
  # -- hallway ----------------------------------------------------------------------------
  shoe rack: {synonyms: [shoe shelf], is_a: {rack: 0.7, shelf: 0.4}}
  shoe cabinet: {synonyms: [shoe cupboard], is_a: {cabinet: 0.8}}
  coat rack: {synonyms: [coat stand, hat stand, coat hooks, coat hook], is_a: {rack: 0.7}}
  coat: {synonyms: [jacket, raincoat]}
  umbrella: {synonyms: [umbrellas]}
  umbrella stand: {synonyms: []}
  key holder: {synonyms: [key rack, key hook, keys]}
  bench: {synonyms: [shoe bench, hallway bench], is_a: {seat: 0.8}}
  # -- lighting, climate, fixtures --------------------------------------------------------
  lamp: {synonyms: [light, lights]}
  floor lamp: {synonyms: [standing lamp, standard lamp, torchiere], is_a: {lamp: 0.9}}
  table lamp: {synonyms: [bedside lamp, night lamp], is_a: {lamp: 0.9}}
  ceiling lamp: {synonyms: [ceiling light, pendant lamp, pendant light, light fixture, ceiling fixture], is_a: {lamp: 0.8}}
  chandelier: {synonyms: [], is_a: {ceiling lamp: 0.9}}
  wall lamp: {synonyms: [wall light, sconce, wall sconce], is_a: {lamp: 0.8}}
  radiator: {synonyms: [radiators], is_a: {heater: 0.6}}
  fan: {synonyms: [electric fan, standing fan, desk fan, floor fan]}
  ceiling fan: {synonyms: [], is_a: {fan: 0.9}}
  air conditioner: {synonyms: [ac, air conditioning, aircon, air conditioner unit, ac unit]}
  air purifier: {synonyms: [humidifier, dehumidifier]}
  thermostat: {synonyms: []}
  light switch: {synonyms: [switch, switches, light switches]}
  power outlet: {synonyms: [outlet, socket, electrical outlet, wall socket]}
  smoke detector: {synonyms: [smoke alarm]}
  vent: {synonyms: [air vent]}
  # -- children ---------------------------------------------------------------------------
  toy: {synonyms: [toys, plaything]}
  stuffed animal: {synonyms: [teddy bear, teddy, plush toy, stuffed toy, soft toy, plushie], is_a: {toy: 0.8}}
  doll: {synonyms: [dolls, action figure], is_a: {toy: 0.8}}
  ball: {synonyms: [football, soccer ball, basketball, beach ball], is_a: {toy: 0.5}}
  board game: {synonyms: [puzzle, game box, jigsaw puzzle], is_a: {toy: 0.5}}
  toy car: {synonyms: [toy truck, toy train], is_a: {toy: 0.9}}
  toy chest: {synonyms: [toy box], is_a: {chest: 0.6, box: 0.5}}
  changing table: {synonyms: [baby changing table, changing station], is_a: {table: 0.5}}
  stroller: {synonyms: [pram, buggy, pushchair]}
  play mat: {synonyms: [playmat, baby mat], is_a: {rug: 0.5}}
  # -- gym --------------------------------------------------------------------------------
  treadmill: {synonyms: [running machine]}
  exercise bike: {synonyms: [stationary bike, spin bike]}
  rowing machine: {synonyms: [rower]}
  weights rack: {synonyms: [dumbbell rack, weight rack], is_a: {rack: 0.6}}
  dumbbell: {synonyms: [dumbbells, weights, kettlebell]}
  yoga mat: {synonyms: [exercise mat, gym mat], is_a: {rug: 0.3}}
  exercise ball: {synonyms: [yoga ball, gym ball, stability ball], is_a: {ball: 0.6}}
  # -- garage -----------------------------------------------------------------------------
  bicycle: {synonyms: [bike]}
  tool cabinet: {synonyms: [tool chest], is_a: {cabinet: 0.6}}
  workbench: {synonyms: [work bench, work table], is_a: {table: 0.4}}
  toolbox: {synonyms: [tool box, toolkit], is_a: {box: 0.6}}
  ladder: {synonyms: [step ladder, stepladder]}
  lawn mower: {synonyms: [lawnmower, mower]}
  tire: {synonyms: [tyre, tires, tyres, spare tire]}
  paint can: {synonyms: [paint bucket, paint tin, can of paint]}
  # -- everywhere -------------------------------------------------------------------------
  cabinet: {synonyms: [cupboard, cabinets, storage cabinet]}
  stool: {synonyms: [bar stool, step stool], is_a: {seat: 0.8}}
  trash can: {synonyms: [bin, garbage can, wastebasket, waste bin, trash bin, dustbin, rubbish bin]}
  # -- broader categories (hypernyms): the names a person uses for many kinds --------------
  # is_a weights say how readily a person calls the narrower thing by the broader name.
  table: {synonyms: []}
  seat: {synonyms: [seating]}
  rack: {synonyms: []}
  heater: {synonyms: [space heater, electric heater]}
  decoration: {synonyms: [decor, ornament, knick knack]}
  # house structure
  door: {synonyms: [doorway, doorframe, door frame]}
  window: {synonyms: [windows, window frame, window pane, windowpane]}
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
  # look-alikes of the larger vocabulary
  - [pillow, cushion]
  - [blanket, towel, clothes]
  - [curtain, blind, shower curtain]
  - [radiator, heater, air conditioner]
  - [fan, ceiling fan, ceiling lamp]
  - [tv, monitor, laptop]
  - [keyboard, piano]
  - [cup, mug, drinking glass, jar]
  - [plate, bowl, tray]
  - [pot, pan, kettle]
  - [jar, vase, bottle, candle]
  - [book, magazine, paper stack, folder]
  - [box, tissue box, toolbox, storage bin, jewelry box]
  - [basket, laundry basket, storage bin]
  - [photo frame, picture, poster, mirror, calendar]
  - [whiteboard, bulletin board, picture]
  - [toaster, microwave]
  - [coffee machine, kettle, blender]
  - [side table, nightstand, stool, ottoman]
  - [ottoman, stool, bean bag]
  - [console table, sideboard, desk]
  - [kitchen cabinet, wall cabinet, cabinet]
  - [bathroom cabinet, vanity, cabinet]
  - [display cabinet, bookshelf, cabinet]
  - [shoe cabinet, shoe rack, cabinet]
  - [speaker, stereo]
  - [toy, stuffed animal, doll, ball]
  - [shoe, boots, slippers]
  - [bag, backpack, suitcase]
  - [statue, vase, decoration, trophy]
  - [doormat, bath mat, rug, play mat, yoga mat]
  - [floor lamp, coat rack, plant]
  - [table lamp, desk lamp, vase]
  - [wall lamp, clock, mirror]
  - [soap dispenser, shampoo, toiletry, bottle]
  - [toilet paper, paper towel, tissue box]
  - [dumbbell, weights rack]
  - [chest, toy chest, box]
  - [flower, plant, vase]
  - [dressing table, desk, vanity]
  - [towel rack, towel, drying rack]
  - [light switch, power outlet, thermostat]
  - [smoke detector, vent, ceiling lamp]
  - [sofa bed, sofa, bed]
  - [bunk bed, bed]
  - [recliner, armchair]
  - [rocking chair, armchair, chair]
  - [computer, laptop, printer, router]
  - [coat, clothes, towel]
  - [hat, bag]
  - [stroller, high chair]
  - [changing table, dresser]
  - [workbench, tool cabinet, desk]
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
materials: [wood, metal, plastic, glass, fabric, leather, ceramic, stone, wicker, paper, rubber]
sizes: [small, medium, large]
shapes: [round, square, rectangular, tall, low]
