"""The English lexicon of the rule-based parser: attribute words, relation phrases, room
aliases, instruction leads and determiners.

The package vocabulary (``core/data/vocabulary.yaml``) names what the simulator builds; this
lexicon names what people write. Attribute words map to ``(kind, value)``; a vocabulary value
("wood", "grey", "tall") is always written as the vocabulary writes it, so goals about the
simulated world compare equal to the generator's. Colours are the CSS / X11 names (spaces
kept: "light sea green"), their one-word spellings ("lightseagreen"), "gray" spelled "grey",
and compounds built by :func:`colour_compound` ("dark blue", "off-white", "blue-green",
"reddish").
"""

from __future__ import annotations

import re

# -- colours ------------------------------------------------------------------------------
CSS_COLOURS: tuple[str, ...] = (
    "alice blue", "antique white", "aqua", "aquamarine", "azure", "beige", "bisque", "black",
    "blanched almond", "blue", "blue violet", "brown", "burlywood", "cadet blue", "chartreuse",
    "chocolate", "coral", "cornflower blue", "cornsilk", "crimson", "cyan", "dark blue",
    "dark cyan", "dark goldenrod", "dark grey", "dark green", "dark khaki", "dark magenta",
    "dark olive green", "dark orange", "dark orchid", "dark red", "dark salmon",
    "dark sea green", "dark slate blue", "dark slate grey", "dark turquoise", "dark violet",
    "deep pink", "deep sky blue", "dim grey", "dodger blue", "firebrick", "floral white",
    "forest green", "fuchsia", "gainsboro", "ghost white", "gold", "goldenrod", "grey", "green",
    "green yellow", "honeydew", "hot pink", "indian red", "indigo", "ivory", "khaki",
    "lavender", "lavender blush", "lawn green", "lemon chiffon", "light blue", "light coral",
    "light cyan", "light goldenrod yellow", "light grey", "light green", "light pink",
    "light salmon", "light sea green", "light sky blue", "light slate grey",
    "light steel blue", "light yellow", "lime", "lime green", "linen", "magenta", "maroon",
    "midnight blue", "mint cream", "misty rose", "moccasin", "navajo white", "navy",
    "old lace", "olive", "olive drab", "orange", "orange red", "orchid", "pale goldenrod",
    "pale green", "pale turquoise", "pale violet red", "papaya whip", "peach puff", "peru",
    "pink", "plum", "powder blue", "purple", "rebecca purple", "red", "rosy brown",
    "royal blue", "saddle brown", "salmon", "sandy brown", "sea green", "seashell", "sienna",
    "silver", "sky blue", "slate blue", "slate grey", "snow", "spring green", "steel blue",
    "tan", "teal", "thistle", "tomato", "turquoise", "violet", "wheat", "white", "white smoke",
    "yellow", "yellow green",
)  # fmt: skip
"""The CSS Color Module 4 keywords (= X11 names), "gray" spelled "grey", words spaced, less the
nine "medium …" names: "medium" is a size ("a medium blue chair" is medium-sized and blue, as the
episode generator writes it)."""

EXTRA_COLOURS: tuple[str, ...] = (
    "navy blue", "cream", "off white", "charcoal", "burgundy", "mustard", "copper", "bronze",
    "mauve", "lilac", "taupe", "rust", "peach", "mint", "mint green", "emerald", "sage",
    "sage green", "ochre", "amber", "jet black", "baby blue", "sky", "bright red",
    "multicolored", "multicoloured", "colorful", "colourful", "rainbow", "golden", "silvery",
    "transparent", "clear", "dark", "light", "pastel", "neon", "blonde", "natural",
)  # fmt: skip
"""Common household colour words outside CSS."""

COLOUR_MODIFIERS: tuple[str, ...] = (
    "dark", "light", "pale", "deep", "bright", "pastel", "dull", "muted", "vivid", "rich",
    "warm", "cool", "soft", "hot", "neon", "dusty", "off",
)  # fmt: skip
"""Words that make a compound colour with a following colour ("dark blue", "off white")."""

AMBIGUOUS_COLOURS = frozenset(
    {"linen", "chocolate", "tomato", "lime", "wheat", "snow", "peru", "orchid", "plum", "sky",
     "clear", "natural", "light", "dark", "rust", "mint", "peach", "salmon", "coral", "olive"}
)  # fmt: skip
"""One-word colour names that are also nouns ("a linen closet", "a light switch"): a colour
only when another modifier stands between it and the head ("a light grey rug")."""

_SPELLING = {"gray": "grey", "colored": "coloured", "multicolored": "multicoloured",
             "colorful": "colourful", "offwhite": "off white"}  # fmt: skip


def _canonical_colour(name: str) -> str:
    return " ".join(_SPELLING.get(w, w) for w in name.split())


def colour_names() -> dict[str, str]:
    """Every single colour name as written → its canonical value (spaced, British "grey")."""
    out: dict[str, str] = {}
    for c in (*CSS_COLOURS, *EXTRA_COLOURS):
        canon = _canonical_colour(c)
        out[c] = canon
        out[c.replace("grey", "gray")] = canon
        if " " in c:
            out[c.replace(" ", "")] = canon
            out[c.replace(" ", "").replace("grey", "gray")] = canon
    out["gray"] = "grey"
    out["off white"] = "off-white"
    out["offwhite"] = "off-white"
    return out


_ISH = re.compile(r"^([a-z]+?)(?:d|)ish$")


def colour_compound(words: list[str], colours: dict[str, str]) -> tuple[str, int] | None:
    """The colour that ``words`` start with and how many words it takes, or ``None``.

    Reads a named colour of up to three words, then the compounds people write: a modifier
    and a colour ("dark blue", "off-white" — hyphens arrive as separate words), two colours
    joined ("blue green" → "blue-green"), and "-ish" colours ("reddish", "bluish").
    """
    for n in (3, 2, 1):
        if len(words) >= n:
            phrase = " ".join(words[:n])
            if phrase in colours:
                value = colours[phrase]
                # a named colour followed by another colour: "blue green" → "blue-green"
                if (
                    n == 1
                    and len(words) > 1
                    and words[1] in colours
                    and words[0] not in COLOUR_MODIFIERS
                    and words[1] not in AMBIGUOUS_COLOURS
                ):
                    return f"{value}-{colours[words[1]]}", 2
                return value, n
    if len(words) >= 2 and words[0] in COLOUR_MODIFIERS and words[1] in colours:
        sep = "-" if words[0] == "off" else " "
        return f"{words[0]}{sep}{colours[words[1]]}", 2
    if words:
        m = _ISH.match(words[0])
        if m:
            stem = m.group(1)
            for cand in (stem, stem + "e", stem[:-1] if stem.endswith(stem[-1] * 2) else stem):
                if cand in colours:
                    return words[0], 1
            if words[0] in ("bluish", "greyish", "grayish", "pinkish", "purplish"):
                return _canonical_colour(words[0]), 1
    return None


# -- other attributes ---------------------------------------------------------------------
MATERIALS: dict[str, str] = {
    "wood": "wood", "wooden": "wood", "timber": "wood", "oak": "oak", "pine": "pine",
    "walnut": "walnut", "mahogany": "mahogany", "teak": "teak", "bamboo": "bamboo",
    "metal": "metal", "metallic": "metal", "steel": "steel", "stainless": "stainless steel",
    "stainless steel": "stainless steel",
    "iron": "iron", "wrought iron": "wrought iron", "cast iron": "cast iron",
    "aluminium": "aluminium", "aluminum": "aluminium", "brass": "brass", "chrome": "chrome",
    "plastic": "plastic", "acrylic": "acrylic", "vinyl": "vinyl", "rubber": "rubber",
    "glass": "glass", "mirrored": "mirrored", "fabric": "fabric", "cloth": "fabric",
    "upholstered": "upholstered", "velvet": "velvet", "cotton": "cotton", "wool": "wool",
    "woolen": "wool", "woollen": "wool", "knitted": "knitted", "linen fabric": "linen",
    "leather": "leather", "faux leather": "faux leather", "suede": "suede",
    "ceramic": "ceramic", "porcelain": "porcelain", "clay": "clay", "terracotta": "terracotta",
    "stone": "stone", "marble": "marble", "granite": "granite", "concrete": "concrete",
    "brick": "brick", "tiled": "tiled", "wicker": "wicker", "rattan": "rattan",
    "straw": "straw", "paper": "paper", "cardboard": "cardboard", "wire": "wire",
}  # fmt: skip
SIZES: dict[str, str] = {
    "big": "large", "large": "large", "huge": "large", "giant": "large", "massive": "large",
    "oversized": "large", "small": "small", "little": "small", "tiny": "small", "mini": "small",
    "miniature": "small", "medium": "medium", "mid sized": "medium", "medium sized": "medium",
    "long": "long", "short": "short", "wide": "wide", "narrow": "narrow", "thin": "thin",
    "thick": "thick", "slim": "thin", "bulky": "large", "full length": "full-length",
    "double": "double", "king size": "king-size", "queen size": "queen-size", "single": "single",
}  # fmt: skip
SHAPES: dict[str, str] = {
    "round": "round", "circular": "round", "square": "square", "rectangular": "rectangular",
    "oblong": "rectangular", "oval": "oval", "tall": "tall", "low": "low", "flat": "flat",
    "cylindrical": "cylindrical", "curved": "curved", "triangular": "triangular",
    "l shaped": "l-shaped", "u shaped": "u-shaped", "hexagonal": "hexagonal",
    "octagonal": "octagonal", "spherical": "round", "arched": "arched", "tapered": "tapered",
}  # fmt: skip
PATTERNS: dict[str, str] = {
    "striped": "striped", "stripy": "striped", "checkered": "checkered",
    "chequered": "checkered", "checked": "checkered", "plaid": "plaid", "tartan": "plaid",
    "floral": "floral", "flowery": "floral", "patterned": "patterned", "plain": "plain",
    "spotted": "spotted", "dotted": "dotted", "polka dot": "polka-dot", "printed": "printed",
    "geometric": "geometric", "paisley": "paisley", "zebra print": "zebra-print",
    "leopard print": "leopard-print", "solid": "plain", "textured": "textured",
}  # fmt: skip
STATES: dict[str, str] = {
    "open": "open", "opened": "open", "closed": "closed", "shut": "closed", "made": "made",
    "unmade": "unmade", "empty": "empty", "full": "full", "folded": "folded",
    "stacked": "stacked", "rolled": "rolled", "lit": "on", "switched on": "on",
    "turned on": "on", "switched off": "off", "turned off": "off", "broken": "broken",
    "clean": "clean", "dirty": "dirty", "messy": "messy", "tidy": "tidy", "framed": "framed",
    "hanging": "hanging", "mounted": "mounted", "wall mounted": "wall-mounted",
    "ceiling mounted": "ceiling-mounted", "potted": "potted", "filled": "full",
    "unfolded": "unfolded", "half open": "half-open", "ajar": "ajar", "used": "used",
}  # fmt: skip
POSITIONS: dict[str, str] = {
    "left": "left", "leftmost": "left", "right": "right", "rightmost": "right", "top": "top",
    "upper": "top", "bottom": "bottom", "lower": "bottom", "middle": "middle",
    "center": "middle", "centre": "middle", "central": "middle", "first": "first",
    "second": "second", "third": "third", "last": "last", "front": "front", "back": "back",
    "rear": "back", "far": "far", "nearest": "nearest", "closest": "nearest",
    "farthest": "farthest", "furthest": "farthest", "inner": "inner",
    "outer": "outer", "upstairs": "upstairs", "downstairs": "downstairs",
}  # fmt: skip
STYLES: frozenset[str] = frozenset(
    {"modern", "antique", "vintage", "old", "new", "rustic", "classic", "fancy", "simple",
     "decorative", "ornate", "elegant", "shiny", "glossy", "matte", "fluffy", "soft", "hard",
     "cozy", "comfy", "comfortable", "padded", "cushioned", "tufted", "carved", "painted",
     "abstract", "electric", "digital", "analog", "fake",
     "artificial", "real", "leafy", "green leafy", "tiny leafy", "sleek", "heavy", "light weight",
     "portable", "industrial", "traditional", "contemporary", "minimalist", "worn",
     "weathered", "distressed", "polished", "lacquered", "varnished", "glazed",
     "adjustable", "built in", "freestanding", "free standing"}
)  # fmt: skip
"""Descriptive adjectives with no kind of their own (kind ``style``). Words that make compound
nouns ("rocking chair", "folding table", "wall clock") are not here: they stay in the phrase."""

ATTRIBUTE_TABLES: tuple[tuple[str, dict[str, str]], ...] = (
    ("material", MATERIALS),
    ("size", SIZES),
    ("shape", SHAPES),
    ("pattern", PATTERNS),
    ("state", STATES),
    ("position", POSITIONS),
)
"""Attribute kinds with their written word → value tables (colours are handled apart)."""

# -- relations ----------------------------------------------------------------------------
RELATION_PHRASES: dict[str, str] = {
    "near": "near", "near to": "near", "nearby": "near", "close to": "near",
    "closest to": "near", "nearest to": "near", "not far from": "near", "at": "near",
    "next to": "beside", "beside": "beside", "besides": "beside", "by": "beside",
    "alongside": "beside", "adjacent to": "beside", "right next to": "beside",
    "right beside": "beside", "directly next to": "beside", "to the side of": "beside",
    "on": "on", "on top of": "on", "atop": "on", "upon": "on", "onto": "on",
    "sitting on": "on", "placed on": "on", "resting on": "on", "lying on": "on",
    "standing on": "on", "that is on": "on", "which is on": "on", "on the top of": "on",
    "under": "under", "underneath": "under", "beneath": "under", "below": "below",
    "down below": "below", "above": "above", "over": "above", "hanging above": "above",
    "hanging over": "above", "mounted above": "above", "in front of": "in_front_of",
    "before": "in_front_of", "directly in front of": "in_front_of",
    "right in front of": "in_front_of", "behind": "behind", "in back of": "behind",
    "at the back of": "behind", "between": "between", "in between": "between",
    "left of": "left_of", "to the left of": "left_of", "on the left of": "left_of",
    "on the left side of": "left_of", "to the left side of": "left_of",
    "at the left of": "left_of", "right of": "right_of", "to the right of": "right_of",
    "on the right of": "right_of", "on the right side of": "right_of",
    "to the right side of": "right_of", "at the right of": "right_of",
    "at the foot of": "at_foot_of", "at foot of": "at_foot_of", "by the foot of": "at_foot_of",
    "near the foot of": "at_foot_of", "at the end of": "at_foot_of",
    "at the head of": "at_head_of", "at head of": "at_head_of",
    "near the head of": "at_head_of", "with": "with", "that has": "with", "which has": "with",
    "having": "with", "holding": "with", "containing": "with", "that holds": "with",
    "full of": "with", "filled with": "with", "covered with": "with", "covered in": "with",
    "hanging on": "on", "hung on": "on", "mounted on": "on", "hanging from": "on",
    "with a": "with", "against": "against", "leaning against": "against",
    "up against": "against", "pushed against": "against", "facing": "facing",
    "that faces": "facing", "facing towards": "facing", "facing toward": "facing",
    "across from": "across_from", "opposite": "across_from", "opposite to": "across_from",
    "opposite of": "across_from", "across the room from": "across_from",
    "inside": "inside", "inside of": "inside", "within": "inside", "in": "inside",
    "in the corner of": "in_corner_of", "in a corner of": "in_corner_of",
    "in the corner by": "in_corner_of", "around": "around", "surrounding": "around",
}  # fmt: skip
"""Relation phrases as written → canonical relation (:data:`~sapnav_bt.core.types.RELATION_KINDS`).
Matched longest first; ``"that has"``/``"with"`` after a room introduce a region instead."""

LEGACY_NEAR = frozenset({"near", "next to", "beside", "by", "close to", "near to"})
"""The phrases the first parser read, all as "near" (kept for its flat relation attribute)."""

# -- rooms --------------------------------------------------------------------------------
ROOM_ALIASES: dict[str, str] = {
    "rec room": "playroom", "recreation room": "playroom", "rec": "playroom",
    "games room": "playroom", "tv room": "living room", "den": "living room",
    "living area": "living room", "lounge room": "living room", "living": "living room",
    "family area": "living room", "sitting area": "living room", "great room": "living room",
    "foyer": "hallway", "entrance": "hallway", "entrance hall": "hallway", "entry": "hallway",
    "lobby": "hallway", "hall way": "hallway", "passage": "hallway", "landing": "hallway",
    "toilet": "bathroom", "wc": "bathroom", "powder room": "bathroom", "ensuite": "bathroom",
    "en suite": "bathroom", "half bath": "bathroom",
    "master bathroom": "bathroom", "lavatory": "bathroom", "shower room": "bathroom",
    "kitchen area": "kitchen", "pantry": "kitchen", "dinning room": "dining room",
    "eating area": "dining room", "breakfast nook": "dining room",
    "guest bedroom": "bedroom", "main bedroom": "bedroom", "kid's room": "nursery",
    "kids' room": "nursery", "child's room": "nursery", "children's room": "nursery",
    "childrens room": "nursery", "office room": "office", "work room": "office",
    "study room": "office", "workspace": "office", "gym room": "gym",
    "home gym": "gym", "laundromat": "laundry room", "mud room": "laundry room",
    "mudroom": "laundry room", "walk in closet": "closet",
    "dressing room": "closet", "storage": "closet", "car port": "garage", "carport": "garage",
    "workshop": "garage", "book room": "library",
}  # fmt: skip
"""LangMap / HM3D room names (and common ones) onto the vocabulary's room types."""

PLACE_WORDS = frozenset(
    {"room", "area", "attic", "basement", "cellar", "loft", "porch", "patio", "balcony",
     "terrace", "deck", "yard", "garden", "backyard", "veranda", "sunroom", "conservatory",
     "studio", "staircase", "stairs", "stairway", "stairwell", "spa", "sauna", "bar", "cinema",
     "theater", "theatre", "outdoor", "outdoors", "outside", "house", "home", "apartment",
     "flat", "floor", "upstairs", "downstairs", "wing", "suite", "nook", "space", "corridor"}
)  # fmt: skip
"""Head words that name a place: "in the X" with such an X is a room (an unknown one is an
error naming the nearest room types), never a relation to an object."""

# -- the rest of a sentence ---------------------------------------------------------------
LEADS: tuple[str, ...] = (
    "please", "can you", "could you", "would you", "will you", "i want you to",
    "i need you to", "i'd like you to", "i would like you to", "help me", "help me find",
    "find me", "find", "go find", "go to", "go and find", "go over to", "go look for",
    "bring me to", "bring me", "take me to", "navigate to", "walk to", "move to", "head to",
    "head over to", "locate", "look for", "search for", "where is", "where's", "show me",
    "get to", "get me", "try to find", "now", "then", "next", "ok", "okay", "hey", "robot",
    "i'm looking for", "im looking for", "i am looking for", "let's find", "lets find",
    "point to", "approach", "reach", "visit", "fetch", "grab", "get", "seek", "spot",
    "identify", "search", "look at", "go near", "stop at", "stop by", "go", "to",
)  # fmt: skip
"""Words before the target ("please find", "can you go to"), stripped repeatedly."""

TRAILERS: tuple[str, ...] = (
    "please", "for me", "thanks", "thank you", "now", "quickly", "right now", "asap",
)  # fmt: skip
"""Words after the target ("... please"), stripped repeatedly."""

DETERMINERS = frozenset(
    {"the", "a", "an", "my", "our", "your", "his", "her", "their", "its", "that", "this",
     "these", "those", "some", "any", "one", "each", "every", "another", "other", "all",
     "both", "either", "certain", "particular", "specific", "same", "there",
     "two", "three", "four", "few", "several", "of"}
)  # fmt: skip
"""Determiners, possessives and quantifiers a noun phrase may start with ("one of the")."""

ARTICLE_WORDS = frozenset({"the", "a", "an", "my", "our", "your", "that", "this", "some", "any"})
"""The determiners the first parser stripped (others stay part of the phrase there)."""

NOTE_MARKERS: tuple[str, ...] = ("note:", "notes:", "nb:", "n.b.", "annotator", "comment:")
"""Words that open an annotator's note in a LangMap description (removed with the note)."""

KNOWN_NOUNS = frozenset(
    {"table", "side table", "end table", "curtain", "curtains", "blanket", "radiator", "fan",
     "ceiling fan", "vanity", "nightlight", "window", "blind", "shutter", "towel rack",
     "cushion", "quilt", "duvet", "sheet", "mattress", "headboard", "footboard", "drawer",
     "handle", "knob", "faucet", "tap", "soap", "soap dispenser", "toothbrush", "toilet paper",
     "tissue", "tissues", "tissue box", "basket", "bucket", "broom", "mop", "vacuum", "iron",
     "hanger", "clothes", "shoe", "shoes", "boot", "boots", "slipper", "bag", "backpack",
     "suitcase", "umbrella", "hat", "jacket", "coat", "shirt", "dress", "candle", "candlestick",
     "sculpture", "statue", "figurine", "ornament", "decoration", "poster", "calendar", "map",
     "board", "whiteboard", "blackboard", "chalkboard", "keyboard", "mouse", "monitor",
     "screen", "phone", "telephone", "remote", "remote control", "router", "cable", "wire",
     "charger", "outlet", "switch", "light switch", "thermostat", "alarm", "smoke detector",
     "vent", "heater", "air conditioner", "humidifier", "purifier", "plate", "dish", "dishes",
     "glass", "wine glass", "jar", "can", "pot", "pan", "kettle", "toaster", "blender", "mixer",
     "coffee maker", "coffee machine", "oven", "range hood", "hood", "sink", "tray",
     "cutting board",
     "knife", "fork", "spoon", "utensil", "napkin", "tablecloth", "placemat", "fruit", "apple",
     "banana", "orange", "flower", "flowers", "vase", "pillow", "rug", "mat", "doormat", "stair",
     "stairs", "staircase", "railing", "banister", "column", "pillar", "beam", "ceiling",
     "wall", "floor", "corner", "shelf", "rack", "hook", "stand", "nightstand", "ottoman",
     "footstool", "pouf", "beanbag", "bean bag", "recliner", "loveseat", "futon", "hammock",
     "bunk bed", "cradle", "high chair", "playpen", "toy", "doll", "ball", "game", "puzzle",
     "guitar", "drum", "piano", "speaker", "stereo", "radio", "record player",
     "projector", "camera", "painting", "print", "photograph", "photo", "frame",
     "mirror", "clock", "watch", "lamp", "lampshade", "chandelier", "sconce", "bulb", "fixture",
     "plant", "tree", "cactus", "succulent", "planter", "bin", "container", "crate",
     "chest", "trunk", "locker", "cupboard", "pantry", "hutch", "credenza", "console",
     "cabinet", "counter", "bar", "island", "stool", "bench", "seat", "chair",
     "sofa", "couch", "desk", "bed", "crib", "wardrobe", "closet", "dresser", "bookcase",
     "book", "books", "magazine", "newspaper", "paper", "papers", "folder", "binder",
     "notebook", "pen", "pencil", "printer", "computer", "laptop", "tablet", "tv", "television",
     "towel", "bathrobe", "robe", "bathtub", "tub", "shower", "shower curtain", "toilet",
     "bidet", "urinal", "scale", "hamper", "bottle", "cup", "mug", "bowl", "box", "stack",
     "pile", "bunch", "set", "pair", "row", "collection", "shower head", "step", "ladder",
     "tool", "toolbox", "bicycle", "bike", "car", "treadmill", "dumbbell", "weight", "yoga mat",
     "door", "doorway", "gate", "fence", "fireplace", "mantel", "mantelpiece", "chimney",
     "tower", "post", "pole", "rod", "shade", "canopy", "net", "stove", "microwave",
     "refrigerator", "fridge", "freezer", "dishwasher", "washer", "dryer", "tumble dryer",
     "water heater", "boiler", "pipe", "tank", "fountain", "aquarium", "cage", "bed frame",
     "pet bed", "dog bed", "litter box", "cat tree", "plush", "teddy", "sign", "label", "note",
     "art", "artwork", "decor", "wreath", "garland", "light", "lights", "wine"}
)  # fmt: skip
"""Household nouns outside the vocabulary (LangMap's kind of categories): a head noun here is
kept as written, never "corrected" to a vocabulary word one typo away ("tower" is no
"towel")."""

GENERIC_HEADS = frozenset(
    {"one", "ones", "thing", "things", "object", "objects", "item", "items", "stuff"}
)
"""Heads that name no object ("the red one"): the phrase names attributes only."""

NP_TAIL_FILLERS = frozenset(
    {"that", "which", "is", "are", "sits", "sitting", "stands", "standing", "located",
     "placed", "positioned", "lying", "set", "found", "kept", "that's", "thats", "right",
     "just", "directly", "situated", "it's", "its", "there"}
)  # fmt: skip
"""Words between a noun phrase and its relation ("the lamp that is next to ..."), dropped."""
