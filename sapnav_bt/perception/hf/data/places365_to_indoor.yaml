# Our indoor room types (core/data/vocabulary.yaml) → Places365 category names, as written in
# the official categories_places365.txt without the leading "/x/" (the line
# "/g/gymnasium/indoor N" is "gymnasium/indoor"). A room type's logit is the logsumexp of its classes' logits.
# Only names that are real Places365 classes are listed; a class appears under one room type.
bedroom: [bedroom, bedchamber, hotel_room, dorm_room]
bathroom: [bathroom, shower]
kitchen: [kitchen, galley, pantry]
living room: [living_room, television_room, recreation_room, home_theater]
dining room: [dining_room, dining_hall]
office: [office, home_office, computer_room, office_cubicles]
hallway: [corridor, entrance_hall, lobby, staircase]
laundry room: [laundromat, utility_room]
closet: [closet, dressing_room, storage_room]
nursery: [nursery, childs_room]
gym: [gymnasium/indoor]
playroom: [playroom]
library: [library/indoor, bookstore]
garage: [garage/indoor]
