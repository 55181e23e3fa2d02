"""What rooms and objects are for: the offline director's written knowledge.

A language model knows that a chef works in a kitchen and that a bedroom is
restful; the offline director is told.  Every room kind carries the names
people use for it, the phrases the image-text encoder recognises it by, and
short sentences about what happens there (activities), who uses it (people)
and how it feels (moods).  The sentences are embedded once with the shipped
sentence encoder; a clause that names no room or object is matched against
them by meaning (`grounding.py`).

Nothing here comes from a scene's labels: whether a building has a room or
an object is decided from its scan.  The table is about buildings in
general, including places the embedded scenes lack, so that a request for
them is recognised and refused by name rather than ignored.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class RoomKind:
    name: str  # canonical, as the director writes it
    names: tuple[str, ...]  # what people call it (singular; plurals are derived)
    encoder_phrases: tuple[str, ...]  # room words the image-text encoder was trained on
    activities: tuple[str, ...] = ()
    people: tuple[str, ...] = ()
    moods: tuple[str, ...] = ()
    # Kinds that can stand in for this one when the building has none of it
    # ("the living room" of a house with an open living area).
    stand_ins: tuple[str, ...] = ()


@dataclass(frozen=True)
class ObjectKind:
    name: str  # canonical, as the director writes it
    names: tuple[str, ...]
    encoder_phrases: tuple[str, ...]  # object words the encoder was trained on
    rooms: tuple[str, ...]  # room kinds it is usually found in ("*": any)
    uses: tuple[str, ...] = ()


ROOMS: tuple[RoomKind, ...] = (
    RoomKind(
        "entrance",
        ("entrance", "entryway", "entry", "foyer", "front door", "entrance hall", "vestibule", "reception",
         "lobby", "doorway", "way in", "front of the house", "mudroom"),
        ("entrance",),
        ("people arrive and are welcomed at the entrance", "guests hang their coats and take off their shoes",
         "the first thing a visitor sees when they walk in", "a host greets and seats arriving customers",
         "check in on arrival", "leave keys, umbrellas and bags by the door", "wait to be shown to a table",
         "come in from the street", "say hello and goodbye at the door"),
        ("a visitor or guest arriving", "a host or hostess greeting people", "a courier at the door",
         "someone coming home", "new arrivals"),
        ("welcoming first impression", "inviting", "friendly and open", "a warm welcome"),
    ),
    RoomKind(
        "living room",
        ("living room", "living area", "lounge", "sitting room", "family room", "den", "front room", "tv room",
         "great room"),
        ("living room",),
        ("relax on the sofa and watch television", "read a book in an armchair", "spend the evening together",
         "entertain friends and chat", "curl up and unwind", "family time and games",
         "put your feet up after a long day at work", "a movie night on the couch", "a lazy weekend afternoon",
         "play board games with the kids", "nap on the couch", "have friends over for drinks and conversation",
         "sit by the window with a cup of tea"),
        ("the family gathering", "friends visiting to hang out", "children playing", "a couple at home in the evening"),
        ("cosy and comfortable", "warm and homely", "spacious and bright", "relaxed", "the heart of the home",
         "full of natural light", "snug and inviting", "lived-in and friendly", "casual and laid-back"),
        ("open living area",),
    ),
    RoomKind(
        "open living area",
        ("open living area", "open plan living area", "open-plan living", "living and dining area", "great room",
         "open space"),
        ("open living area",),
        ("relax by the fireplace on the sofa", "watch television in the evening", "eat dinner at the dining table",
         "entertain guests and host parties", "read by the fire", "unwind after work in the evening",
         "throw a party for friends", "cocktails before dinner", "gather the whole family", "dinner for guests",
         "put your feet up in front of the fire"),
        ("the family gathering in the evening", "guests at a party", "a couple spending the evening in"),
        ("luxurious and elegant", "spacious, open and airy", "modern and stylish", "warm by the fire",
         "grand and impressive", "high-end designer interior", "sophisticated and refined", "lavish",
         "cosy evenings by the fire", "sleek, minimal and uncluttered"),
        ("living room", "dining room"),
    ),
    RoomKind(
        "dining room",
        ("dining room", "dining area", "eating area", "dinner table area"),
        ("dining room",),
        ("eat meals together at the table", "have dinner with family", "host a dinner party",
         "share food with guests", "a holiday feast with the family", "sunday lunch around the table",
         "a candlelit dinner for two", "dinner on a special occasion"),
        ("dinner guests", "the family at mealtimes", "a couple having dinner"),
        ("elegant and formal", "romantic candlelit dinner", "warm and sociable", "festive", "intimate dinner"),
        ("dining hall", "open living area", "breakfast nook"),
    ),
    RoomKind(
        "kitchen",
        ("kitchen", "cooking area", "kitchenette", "galley"),
        ("kitchen",),
        ("cook meals and prepare food", "bake, boil and fry on the stove", "wash the dishes at the sink",
         "keep groceries in the fridge", "make coffee and breakfast", "bake bread and cakes in the oven",
         "chop vegetables on the counter", "try out new recipes", "make a snack", "load the dishwasher"),
        ("a home cook or someone who loves cooking", "a parent making dinner", "a baker", "a chef at home",
         "a foodie"),
        ("modern and sleek", "clean and practical", "bright and functional", "well equipped",
         "contemporary with new appliances"),
        ("commercial kitchen",),
    ),
    RoomKind(
        "commercial kitchen",
        ("commercial kitchen", "restaurant kitchen", "professional kitchen", "industrial kitchen",
         "kitchen line", "cookline"),
        ("commercial kitchen",),
        ("chefs cook and plate the dishes", "food preparation and processing", "plate dishes for service",
         "store food at safe temperatures in refrigerators", "clean stainless steel surfaces",
         "food hygiene and safety checks", "line cooks work the stoves during the dinner rush",
         "dishes are washed after service", "prep ingredients before service", "where the food is made"),
        ("a chef or cook at work", "kitchen staff", "a food safety or health inspector checking hygiene",
         "a new cook starting work", "a dishwasher or kitchen porter", "a sous chef"),
        ("sanitary and hygienic", "spotless stainless steel", "busy and professional", "clean and orderly",
         "efficient and well run"),
        ("kitchen",),
    ),
    RoomKind(
        "breakfast nook",
        ("breakfast nook", "nook", "breakfast corner", "breakfast area", "breakfast room"),
        ("breakfast nook",),
        ("eat breakfast by the window", "have a morning coffee", "a quick casual meal",
         "read the news over breakfast", "a slow weekend breakfast", "a cup of coffee in the morning sun"),
        ("the family in the morning", "an early riser"),
        ("sunny and bright", "cosy and casual", "cheerful morning light", "a lazy morning"),
        ("dining room",),
    ),
    RoomKind(
        "dining hall",
        ("dining hall", "dining room", "main hall", "seating area", "restaurant floor", "eating area",
         "front of house dining"),
        ("dining hall",),
        ("customers sit down and eat a meal", "diners are served food at tables", "families and friends eat out",
         "waiters serve guests", "a lunch or dinner out", "celebrate a birthday over a meal",
         "guests are seated and order from the menu"),
        ("a customer or diner", "a waiter or waitress serving", "a family eating out", "a food critic",
         "a couple on a dinner date"),
        ("comfortable and welcoming", "warm and lively", "rustic and charming", "elegant dining",
         "family friendly", "cheerful and relaxed"),
        ("dining room",),
    ),
    RoomKind(
        "bar",
        ("bar", "bar area", "pub", "lounge bar", "cocktail bar", "taproom"),
        ("bar",),
        ("order a drink at the counter", "bartenders pour beer and mix cocktails", "sit on a bar stool with friends",
         "watch the game over a pint", "a night out drinking", "drinks after work", "happy hour",
         "a glass of wine before dinner"),
        ("a bartender or barman at work", "friends out for drinks", "sports fans", "a mixologist"),
        ("lively and buzzing", "fun and social", "intimate and relaxed evening", "nightlife", "loud and busy",
         "classy"),
    ),
    RoomKind(
        "bedroom",
        ("bedroom", "master bedroom", "guest bedroom", "guest room", "spare room", "main bedroom", "kids room",
         "sleeping area", "bed room"),
        ("bedroom", "master bedroom"),
        ("sleep at night in bed", "rest and nap", "get dressed and keep clothes in the wardrobe", "rest after a long day",
         "wake up in the morning", "go to bed", "lie in on a weekend morning", "a good night's sleep",
         "wind down before sleep", "stay the night"),
        ("an overnight guest sleeping", "a couple", "a child going to bed", "visiting parents staying over",
         "someone moving in"),
        ("calm, quiet and restful", "private and peaceful", "cosy and soft", "romantic", "serene and tranquil",
         "like a hotel suite", "a luxurious master suite"),
    ),
    RoomKind(
        "bathroom",
        ("bathroom", "washroom", "restroom", "toilet", "loo", "lavatory", "wc", "ensuite", "en suite",
         "powder room", "shower room", "wet room", "restrooms", "men's room", "ladies' room"),
        ("washroom", "bathroom", "restroom"),
        ("take a shower or a bath", "wash hands at the sink", "use the toilet", "brush teeth and get ready",
         "soak in the tub", "freshen up", "pamper yourself"),
        ("a guest freshening up", "customers using the facilities", "a cleaner scrubbing"),
        ("clean and hygienic", "fresh spa feeling", "sanitary and spotless", "tiled and bright"),
    ),
    RoomKind(
        "hallway",
        ("hallway", "corridor", "hall", "passage", "passageway", "landing", "stairwell", "staircase area"),
        ("hallway",),
        ("walk between rooms", "go up the stairs to the next floor", "pass through on the way to the bedrooms"),
        ("anyone moving through the house",),
        ("long and narrow", "connecting"),
    ),
    RoomKind(
        "storage room",
        ("storage room", "storage", "storeroom", "store room", "pantry", "stockroom", "supply room",
         "dry store", "larder", "utility room"),
        ("storage",),
        ("keep supplies and stock on shelves", "store dry food and ingredients", "deliveries are dropped off",
         "check stock and inventory", "inspectors check that stored food is labelled, dated and kept off the floor",
         "unload boxes from a delivery"),
        ("a delivery driver dropping supplies", "kitchen staff fetching ingredients", "an inspector checking food storage",
         "a supplier or vendor"),
        ("orderly and organised", "clean and tidy storage"),
    ),
    RoomKind(
        "study",
        ("study", "office", "home office", "library", "den", "workroom", "reading room"),
        ("study",),
        ("work at the desk on a computer", "read and write quietly", "do homework", "keep books on the shelves",
         "take video calls", "work from home", "revise for exams", "concentrate without distractions"),
        ("someone working from home", "a writer", "a student doing homework", "a researcher"),
        ("quiet and focused", "scholarly", "calm", "productive"),
    ),
)

OBJECTS: tuple[ObjectKind, ...] = (
    ObjectKind("sofa", ("sofa", "couch", "settee", "loveseat", "sectional"), ("sofa",),
               ("living room", "open living area"), ("sit and relax with the family",)),
    ObjectKind("armchair", ("armchair", "easy chair", "reading chair", "lounge chair"), ("armchair",),
               ("living room", "study", "bedroom"), ("read a book",)),
    ObjectKind("television", ("television", "tv", "telly", "tv set", "flat screen"), ("television", "tv"),
               ("living room", "open living area", "bar", "bedroom"), ("watch a film or the game",)),
    ObjectKind("fireplace", ("fireplace", "hearth", "fire place", "fire", "mantelpiece", "log burner"),
               ("fireplace",), ("living room", "open living area"), ("warm up by the fire",)),
    ObjectKind("dining table", ("dining table", "table", "dinner table", "kitchen table"), ("dining table",),
               ("dining room", "dining hall", "breakfast nook", "open living area"), ("eat a meal",)),
    ObjectKind("chair", ("chair", "seat", "dining chair"), ("chair",),
               ("dining room", "dining hall", "breakfast nook", "open living area")),
    ObjectKind("coffee table", ("coffee table",), ("coffee table",), ("living room", "open living area")),
    ObjectKind("bed", ("bed", "double bed", "king bed", "queen bed"), ("bed",), ("bedroom",), ("sleep",)),
    ObjectKind("wardrobe", ("wardrobe", "closet", "armoire"), ("wardrobe",), ("bedroom",), ("keep clothes",)),
    ObjectKind("dresser", ("dresser", "chest of drawers", "vanity"), ("dresser",), ("bedroom",)),
    ObjectKind("nightstand", ("nightstand", "bedside table", "night table"), ("nightstand",), ("bedroom",)),
    ObjectKind("bathtub", ("bathtub", "tub", "bath", "soaking tub"), ("bathtub",), ("bathroom",),
               ("soak in a hot bath",)),
    ObjectKind("shower", ("shower", "shower cubicle", "walk-in shower"), ("shower",), ("bathroom",)),
    ObjectKind("toilet", ("toilet", "loo seat", "wc pan"), ("toilet",), ("bathroom",)),
    ObjectKind("urinal", ("urinal",), ("urinal",), ("bathroom",)),
    ObjectKind("hand dryer", ("hand dryer", "dryer"), ("hand dryer",), ("bathroom",)),
    ObjectKind("sink", ("sink", "basin", "washbasin", "wash basin"), ("sink",),
               ("bathroom", "kitchen", "commercial kitchen"), ("wash hands and dishes",)),
    ObjectKind("fridge", ("fridge", "refrigerator", "freezer", "cooler"), ("fridge",),
               ("kitchen", "commercial kitchen"), ("keep food cold",)),
    ObjectKind("stove", ("stove", "cooker", "hob", "cooktop", "burner"), ("stove",),
               ("kitchen", "commercial kitchen"), ("cook",)),
    ObjectKind("oven", ("oven",), ("oven",), ("kitchen", "commercial kitchen"), ("bake",)),
    ObjectKind("kitchen island", ("kitchen island", "island"), ("kitchen island",), ("kitchen",)),
    ObjectKind("counter", ("counter", "countertop", "worktop", "kitchen counter", "steel counter", "prep table",
                           "work surface"), ("counter", "steel counter"), ("kitchen", "commercial kitchen")),
    ObjectKind("bar counter", ("bar counter", "bar top", "the bar itself"), ("bar counter",), ("bar",),
               ("order drinks",)),
    ObjectKind("bar stool", ("bar stool", "stool", "barstool"), ("bar stool", "stool"), ("bar", "kitchen")),
    ObjectKind("beer taps", ("beer taps", "taps", "draught taps", "beer tap"), ("beer taps",), ("bar",)),
    ObjectKind("booth", ("booth", "banquette"), ("booth",), ("dining hall",)),
    ObjectKind("host stand", ("host stand", "hostess stand", "reception desk", "podium", "maitre d stand"),
               ("host stand",), ("entrance",), ("greet guests",)),
    ObjectKind("menu board", ("menu board", "menu", "specials board"), ("menu board",), ("entrance",)),
    ObjectKind("coat rack", ("coat rack", "coat stand", "coat hooks"), ("coat rack",), ("entrance",)),
    ObjectKind("bookshelf", ("bookshelf", "bookcase", "books", "library shelves"), ("bookshelf",),
               ("study", "living room", "open living area"), ("read",)),
    ObjectKind("desk", ("desk", "writing desk", "workstation"), ("desk",), ("study",), ("work",)),
    ObjectKind("shelf", ("shelf", "shelves", "shelving", "racks", "rack"), ("shelf",),
               ("storage room", "bar", "commercial kitchen")),
    ObjectKind("crate", ("crate", "crates", "boxes"), ("crate",), ("storage room",)),
    ObjectKind("stairs", ("stairs", "staircase", "stairway", "stair"), ("stairs",), ("hallway",),
               ("go upstairs",)),
    # Decoration can be in any room ("*").
    ObjectKind("painting", ("painting", "artwork", "picture", "paintings on the wall"), ("painting",), ("*",)),
    ObjectKind("plant", ("plant", "houseplant", "greenery", "plants"), ("plant",), ("*",)),
    ObjectKind("mirror", ("mirror",), ("mirror",), ("*",)),
    ObjectKind("window", ("window", "windows"), ("window",), ("*",)),
    ObjectKind("lamp", ("lamp", "floor lamp", "reading lamp"), ("lamp", "floor lamp"), ("*",)),
    ObjectKind("rug", ("rug", "carpet"), ("rug",), ("*",)),
    ObjectKind("sideboard", ("sideboard", "buffet", "credenza"), ("sideboard",), ("dining room", "dining hall")),
    ObjectKind("console table", ("console table", "hall table"), ("console table",), ("entrance", "hallway")),
    ObjectKind("dishwasher", ("dishwasher",), ("dishwasher",), ("kitchen",)),
    ObjectKind("microwave", ("microwave",), ("microwave",), ("kitchen",)),
    ObjectKind("fruit bowl", ("fruit bowl", "fruit"), ("fruit bowl",), ("kitchen", "breakfast nook")),
    ObjectKind("clock", ("clock",), ("clock",), ("kitchen", "breakfast nook")),
    ObjectKind("pot", ("pot", "pots", "pans", "pots and pans", "saucepan"), ("pot",), ("commercial kitchen",)),
    ObjectKind("range hood", ("range hood", "extractor", "extractor hood", "hood"), ("range hood",),
               ("kitchen", "commercial kitchen")),
    ObjectKind("office chair", ("office chair", "desk chair"), ("office chair",), ("study",)),
)

# Roles and activities that span rooms: one sentence supports each room it
# names ("an inspector" checks the kitchen and where food is stored).
SHARED: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("a food safety or health inspector checking hygiene, cooking and food storage", "people",
     ("commercial kitchen", "storage room")),
    ("kitchen staff fetching ingredients and cooking", "people", ("commercial kitchen", "storage room")),
    ("customers eating and drinking", "activity", ("dining hall", "bar")),
    ("guests arriving for dinner and sitting down to eat", "activity", ("entrance", "dining room", "dining hall")),
    ("an overnight guest staying a few nights", "people", ("bedroom", "bathroom")),
    ("a family with young children at home", "people", ("living room", "bedroom", "open living area")),
    ("someone cleaning sinks, taps and tiled surfaces", "people", ("kitchen", "bathroom", "commercial kitchen")),
    ("a buyer viewing a home for sale", "people", ("living room", "open living area", "kitchen", "bedroom")),
)

# Places and things a building may have that no room kind above covers:
# named in a prompt they are subjects the building lacks (refused by name),
# never words to ignore.  Synonyms map to one name, so a refusal names each
# once.
ABSENT_PLACES: dict[str, tuple[str, ...]] = {
    "swimming pool": ("swimming pool", "pool", "indoor pool", "lap pool", "pool house", "poolside"),
    "garden": ("garden", "backyard", "back yard", "yard", "lawn", "front yard", "beer garden", "orchard",
               "flower beds", "vegetable patch"),
    "courtyard": ("courtyard", "atrium", "quad", "cloister"),
    "garage": ("garage", "carport", "workshop", "shed", "tool shed"),
    "parking lot": ("parking lot", "car park", "parking", "parking space", "driveway"),
    "balcony": ("balcony", "terrace", "patio", "deck", "veranda", "porch", "outdoor seating", "outdoor area",
                "outside seating", "sun deck"),
    "roof": ("roof", "rooftop", "roof terrace", "roof garden"),
    "gym": ("gym", "home gym", "fitness room", "workout room", "fitness centre", "fitness center", "yoga studio"),
    "sauna": ("sauna", "steam room", "hot tub", "jacuzzi", "spa room", "whirlpool"),
    "wine cellar": ("wine cellar", "cellar", "basement", "wine room", "wine cave"),
    "attic": ("attic", "loft", "crawl space"),
    "elevator": ("elevator", "escalator"),
    "laundry room": ("laundry room", "laundry", "washing machine", "tumble dryer", "utility closet"),
    "nursery": ("nursery", "baby room", "crib", "cot"),
    "cinema room": ("cinema room", "home cinema", "home theater", "home theatre", "media room", "screening room",
                    "projector"),
    "piano": ("piano", "grand piano", "upright piano", "organ"),
    "aquarium": ("aquarium", "fish tank"),
    "dance floor": ("dance floor", "dj booth", "dj", "karaoke", "live music"),
    "upstairs floor": ("upstairs", "second floor", "first floor", "top floor", "downstairs",
                       "mezzanine", "third floor"),
    "ballroom": ("ballroom", "banquet hall", "function room", "event space", "event hall", "private dining room",
                 "party room", "conference room", "meeting room", "boardroom"),
    "conservatory": ("conservatory", "sunroom", "sun room", "orangery", "greenhouse", "glasshouse", "winter garden"),
    "games room": ("games room", "game room", "playroom", "play room", "billiard room", "pool room",
                   "games area", "arcade", "rumpus room"),
    "pool table": ("pool table", "billiard table", "billiards table", "snooker table", "ping pong table",
                   "table tennis", "foosball table", "dartboard"),
    "sports court": ("tennis court", "basketball court", "squash court", "court", "golf course", "putting green",
                     "playground"),
    "chandelier": ("chandelier", "chandeliers"),
    "fountain": ("fountain", "pond", "water feature", "koi pond"),
    "statue": ("statue", "sculpture", "sculptures", "statues"),
    "waterfront": ("lake", "river", "beach", "sea", "ocean", "waterfront", "dock", "jetty", "boathouse", "marina"),
    "outbuilding": ("barn", "stable", "stables", "guest house", "guesthouse",
                    "annex", "annexe", "granny flat"),
    "walk-in closet": ("walk-in closet", "walk in closet", "dressing room", "closet room"),
    "music room": ("music room", "recording studio", "art studio", "craft room", "sewing room"),
    "chapel": ("chapel", "prayer room"),
    "loading dock": ("loading dock", "loading bay", "back alley", "bin store", "dumpster"),
    "cloakroom": ("cloakroom", "coat check"),
    "bunk beds": ("bunk bed", "bunk beds", "cradle"),
    "pizza oven": ("pizza oven", "wood fired oven", "barbecue", "bbq"),
    "wine rack": ("wine rack", "wine fridge", "wine display"),
    "view": ("view of the city", "city view", "skyline", "mountain view", "sea view"),
}

# What talk about a video's look and feel sounds like: a prompt that names
# no room and fits no room's purpose but reads like these ("make it
# cinematic", "show how modern it is") asks for a tour of the whole
# building in that style, not for nothing.
STYLE_SENTENCES: tuple[str, ...] = (
    "the look, style and mood of a film",
    "how a home looks and feels",
    "the interior design style of a house",
    "a beautiful cinematic video",
    "an atmosphere or vibe",
)

# Words that say how large a place feels ("how spacious it feels", "the
# sense of space", "open and airy"): such a mood is shown by the biggest
# rooms, whose size the map measures.  A lexicon, as the style words are:
# the sentence encoder rates "the rooms of a house" as close to "spacious
# rooms" as "big" is.  "Open on" orders a shot, "a wide view" frames one.
SIZE_WORDS = (r"spacious(?:ness)?|roomy|roominess|open[- ]plan|open(?! (?:on|with))|airy|big(?:ger|gest)?|"
              r"large(?:r|st)?|huge|vast|expansive|expanse|sprawling|generous|wide(?! (?:shot|view|angle))|lofty|"
              r"high ceilings?|grand|size|sized|proportions|"
              r"square (?:feet|footage|metres|meters)|room to breathe|how much room|"
              r"(?:sense|lots|plenty|amount|feeling) of (?:space|room)")

# Groups of rooms people name by role ("the back of house").
ROOM_GROUPS: dict[str, tuple[str, ...]] = {
    "back of house": ("commercial kitchen", "storage room"),
    "staff areas": ("commercial kitchen", "storage room"),
    "front of house": ("entrance", "dining hall", "bar"),
    "private rooms": ("bedroom", "bathroom"),
    "bedrooms and bathrooms": ("bedroom", "bathroom"),
    "wet rooms": ("bathroom",),
    "living spaces": ("living room", "open living area", "dining room", "kitchen"),
    "common areas": ("living room", "open living area", "dining room", "kitchen", "dining hall", "bar", "entrance"),
    "public areas": ("entrance", "dining hall", "bar"),
}


# Where a kind of room belongs: a home's or a business's.  A restaurant's
# eating room is its dining hall and a house's its dining room, whatever a
# single view of the tables suggests; the rest of the building says which.
# Kinds not listed (entrance, bathroom, hallway, storage) belong to both.
ROOM_SETTINGS: dict[str, str] = {
    "living room": "home", "open living area": "home", "dining room": "home", "kitchen": "home",
    "breakfast nook": "home", "bedroom": "home", "study": "home",
    "dining hall": "business", "commercial kitchen": "business", "bar": "business",
}


def kind_in_setting(kind: str, other_kinds: list[str]) -> str:
    """`kind`, or its stand-in of the other setting when most of the other
    rooms (`other_kinds`) that belong to one setting belong to that one."""
    own = ROOM_SETTINGS.get(kind)
    if own is None:
        return kind
    votes = [ROOM_SETTINGS[k] for k in other_kinds if k in ROOM_SETTINGS]
    other = "business" if own == "home" else "home"
    if votes.count(other) <= votes.count(own):
        return kind
    return next((a for a in room_kind(kind).stand_ins if ROOM_SETTINGS.get(a) == other), kind)


def room_kind(name: str) -> RoomKind:
    for r in ROOMS:
        if r.name == name:
            return r
    raise KeyError(name)


def object_kind(name: str) -> ObjectKind:
    for o in OBJECTS:
        if o.name == name:
            return o
    raise KeyError(name)


def usually_in(obj: str, room_kind_name: str) -> bool:
    """Whether the object is one a room of this kind usually holds."""
    rooms = object_kind(obj).rooms
    return "*" in rooms or room_kind_name in rooms


def encoder_object_phrases() -> dict[str, tuple[str, ...]]:
    return {o.name: o.encoder_phrases for o in OBJECTS}


@dataclass(frozen=True)
class Passage:
    room: str  # room kind the sentence is about
    text: str
    facet: str  # "name", "activity", "people", "mood", "object"


def passages() -> list[Passage]:
    """Every sentence of the table, tagged by the room kind it supports."""
    out: list[Passage] = []
    for r in ROOMS:
        out.append(Passage(r.name, f"the {r.name}", "name"))
        out += [Passage(r.name, f"{a} in the {r.name}", "activity") for a in r.activities]
        out += [Passage(r.name, f"{p} in the {r.name}", "people") for p in r.people]
        out += [Passage(r.name, _mood_sentence(m, r.name), "mood") for m in r.moods]
    for o in OBJECTS:
        for room in o.rooms:
            if room == "*":
                continue
            for use in o.uses:
                out.append(Passage(room, f"{use} at the {o.name} in the {room}", "object"))
    for text, facet, rooms in SHARED:
        out += [Passage(room, text, facet) for room in rooms]
    return out


def _mood_sentence(mood: str, room: str) -> str:
    # "a cosy and comfortable living room"; "a warm welcome in the entrance"
    if mood.split()[0] in ("a", "an", "the", "like", "full"):
        return f"{mood} in the {room}"
    return f"a {mood} {room}"


@dataclass
class Lexicon:
    """Every name of the table, normalised: phrase -> (kind, canonical)."""

    phrases: dict[str, tuple[str, str]] = field(default_factory=dict)

    @staticmethod
    def build() -> "Lexicon":
        lex = Lexicon()

        def add(phrase: str, kind: str, canonical: str) -> None:
            for p in {phrase, plural(phrase)}:
                lex.phrases.setdefault(p, (kind, canonical))

        # Rooms before objects, so that "bar" is the room and "the bar
        # counter" the object (longer phrases win anyway).
        for r in ROOMS:
            for n in (r.name, *r.names):
                add(n, "room", r.name)
        for o in OBJECTS:
            for n in (o.name, *o.names):
                add(n, "object", o.name)
        for place, names in ABSENT_PLACES.items():
            for n in names:
                add(n, "absent", place)
        for group in ROOM_GROUPS:
            add(group, "group", group)
        return lex


def plural(phrase: str) -> str:
    if phrase.endswith(("s", "sh", "ch", "x")):
        return phrase if phrase.endswith("s") else phrase + "es"
    if phrase.endswith("y") and phrase[-2:-1] not in "aeiou":
        return phrase[:-1] + "ies"
    return phrase + "s"
