# Director prompt suite, written before the director was tuned.
#
# Each prompt names its scene (the default seed-0 build of the scene) and
# its category, and carries expectations judged against the scene's
# ground-truth labels by analysis/bench_director.py:
#   include: tokens that some shot must film
#   exclude: tokens no shot may film
#   only:    every shot must film one of these tokens
#   order:   the first shots filming these tokens come in this order
#   first / last: the first / last shot films this token
#   shots:   [token, shot type] pairs: some shot filming token has that type
#            (token "*": any shot)
#   pace:    pace every shot has, or [token, pace] pairs
#   count:   number of shots
#   refused: true when the director must refuse (exit 2, one line)
#   warns:   true when the plan must carry a warning (partial match, contradiction)
# A token is a ground-truth room name ("ensuite_washroom") or room type
# ("washroom"), or "obj:<class>" for an object class; a shot films a room
# when its chosen frame was taken in it (by the scan's true pose) and an
# object when the object covers at least 3 % of the frame's label image.
prompts:
# ---------------------------------------------------------------- fine-grained step lists
- {id: fg01, scene: cottage, category: fine_grained, prompt: "Show the living room, then the kitchen, then the bedroom.",
   expect: {include: [living_room, kitchen, bedroom], order: [living_room, kitchen, bedroom]}}
- {id: fg02, scene: cottage, category: fine_grained, prompt: "I want a shot of the sofa, one of the dining table and one of the bed.",
   expect: {include: ["obj:sofa", "obj:dining_table", "obj:bed"]}}
- {id: fg03, scene: cottage, category: fine_grained, prompt: "go to the kitchen and film the stove and the fridge, after that the breakfast nook",
   expect: {include: [kitchen, breakfast_nook], order: [kitchen, breakfast_nook]}}
- {id: fg04, scene: restaurant, category: fine_grained, prompt: "Step 1 the entrance with the host stand. Step 2 the dining hall. Step 3 the bar counter.",
   expect: {include: [entrance, dining_hall, bar], order: [entrance, dining_hall, bar]}}
- {id: fg05, scene: restaurant, category: fine_grained, prompt: "Film the kitchen stoves and then the storage shelves",
   expect: {include: [commercial_kitchen, storage], order: [commercial_kitchen, storage]}}
- {id: fg06, scene: luxury, category: fine_grained, prompt: "show me the study with the desk, the fireplace in the living area and the kitchen island",
   expect: {include: [study, open_living_area, kitchen]}}
- {id: fg07, scene: luxury, category: fine_grained, prompt: "1) entrance 2) the staircase in the hallway 3) master bedroom 4) the bathtub",
   expect: {include: [entrance, hallway, master_bedroom, bathroom], order: [entrance, hallway, master_bedroom, bathroom]}}
- {id: fg08, scene: cottage, category: fine_grained, prompt: "Can you get the tv in the lounge and the wardrobe in the bedroom",
   expect: {include: [living_room, bedroom]}}
- {id: fg09, scene: restaurant, category: fine_grained, prompt: "i need the restrooms and the hand dryers, then the kitchen",
   expect: {include: [restroom, commercial_kitchen], order: [restroom, commercial_kitchen]}}
- {id: fg10, scene: luxury, category: fine_grained, prompt: "Guest bedroom first, followed by the master bedroom and finally the bathroom.",
   expect: {include: [guest_bedroom, master_bedroom, bathroom], order: [guest_bedroom, master_bedroom, bathroom]}}
- {id: fg11, scene: cottage, category: fine_grained, prompt: "shoot the shower and bathtub, then the toilet in the other washroom",
   expect: {include: [washroom], only: [washroom]}}
# ---------------------------------------------------------------- situation / role
- {id: si01, scene: restaurant, category: situation, prompt: "A food inspector is coming. Show what they will check.",
   expect: {include: [commercial_kitchen, storage], exclude: [bar, dining_hall]}}
- {id: si02, scene: restaurant, category: situation, prompt: "Give a customer a feel for dining here",
   expect: {include: [dining_hall], exclude: [storage, commercial_kitchen]}}
- {id: si03, scene: restaurant, category: situation, prompt: "We're hiring a new chef, show them where they'd be working",
   expect: {include: [commercial_kitchen], exclude: [restroom, bar]}}
- {id: si04, scene: cottage, category: situation, prompt: "My parents want to know where they would sleep when they visit",
   expect: {include: [bedroom], exclude: [kitchen, dining_room]}}
- {id: si05, scene: cottage, category: situation, prompt: "Someone who loves to cook is thinking of buying this place. Show them what matters to them.",
   expect: {include: [kitchen], exclude: [bedroom, washroom]}}
- {id: si06, scene: luxury, category: situation, prompt: "A writer wants to see where they could work quietly",
   expect: {include: [study], exclude: [kitchen, bathroom]}}
- {id: si07, scene: restaurant, category: situation, prompt: "show a bartender their new workplace",
   expect: {include: [bar], exclude: [restroom, storage]}}
- {id: si08, scene: cottage, category: situation, prompt: "We are hosting a dinner party; show the guests where we'll eat",
   expect: {include: [dining_room], exclude: [washroom, bedroom]}}
- {id: si09, scene: luxury, category: situation, prompt: "A buyer asked to see where they'd relax in the evening after work",
   expect: {include: [open_living_area], exclude: [bathroom, kitchen]}}
- {id: si10, scene: restaurant, category: situation, prompt: "a delivery driver needs to know where to drop off supplies",
   expect: {include: [storage], exclude: [bar, restroom]}}
- {id: si11, scene: luxury, category: situation, prompt: "Film where a kid could do homework and then where they'd go to bed",
   expect: {include: [study], order: [study, bedroom]}}
- {id: si12, scene: cottage, category: situation, prompt: "a cleaner wants to see which rooms have sinks to scrub",
   expect: {include: [kitchen, washroom], exclude: [bedroom, living_room]}}
# ---------------------------------------------------------------- vibe
- {id: vi01, scene: cottage, category: vibe, prompt: "Make it feel cosy and homely, somewhere you'd curl up with a book",
   expect: {include: [living_room], exclude: [washroom, corridor]}}
- {id: vi02, scene: luxury, category: vibe, prompt: "something that screams luxury and elegance",
   expect: {include: [open_living_area, master_bedroom], exclude: [hallway]}}
- {id: vi03, scene: restaurant, category: vibe, prompt: "capture the lively, buzzing atmosphere of a night out",
   expect: {include: [bar], exclude: [storage, restroom, commercial_kitchen]}}
- {id: vi04, scene: luxury, category: vibe, prompt: "A calm, restful video - the places where you unwind",
   expect: {include: [master_bedroom], exclude: [kitchen, hallway]}}
- {id: vi05, scene: cottage, category: vibe, prompt: "show off how bright and spacious the house is",
   expect: {include: [living_room], exclude: [washroom]}}
- {id: vi06, scene: restaurant, category: vibe, prompt: "I want it to look warm and welcoming for families",
   expect: {include: [dining_hall], exclude: [storage, commercial_kitchen]}}
- {id: vi07, scene: luxury, category: vibe, prompt: "show how spotless and hygienic everything is",
   expect: {include: [bathroom, kitchen], exclude: [study, open_living_area]}}
- {id: vi08, scene: cottage, category: vibe, prompt: "romantic evening vibes",
   expect: {include: [dining_room], exclude: [washroom, corridor, kitchen]}}
- {id: vi09, scene: luxury, category: vibe, prompt: "sleek modern design, nothing cluttered",
   expect: {include: [kitchen, open_living_area], exclude: [hallway]}}
- {id: vi10, scene: restaurant, category: vibe, prompt: "a relaxed, intimate place to grab a drink",
   expect: {include: [bar], exclude: [storage, commercial_kitchen, restroom]}}
- {id: vi11, scene: cottage, category: vibe, prompt: "fresh and clean, a spa feeling",
   expect: {include: [washroom], exclude: [kitchen, dining_room]}}
# ---------------------------------------------------------------- negation / exclusion
- {id: ne01, scene: cottage, category: negation, prompt: "Everything except the bathrooms",
   expect: {include: [living_room, kitchen, bedroom], exclude: [washroom]}}
- {id: ne02, scene: cottage, category: negation, prompt: "Tour the house but skip the kitchen",
   expect: {include: [living_room, bedroom], exclude: [kitchen]}}
- {id: ne03, scene: restaurant, category: negation, prompt: "show the restaurant without the toilets or the storage room",
   expect: {include: [dining_hall], exclude: [restroom, storage]}}
- {id: ne04, scene: restaurant, category: negation, prompt: "Don't go into the kitchen. Show the rest.",
   expect: {include: [dining_hall, bar], exclude: [commercial_kitchen]}}
- {id: ne05, scene: luxury, category: negation, prompt: "walk through the home, avoid the bedrooms, they're private",
   expect: {include: [open_living_area, kitchen], exclude: [master_bedroom, guest_bedroom]}}
- {id: ne06, scene: luxury, category: negation, prompt: "no bathroom and no hallway please, the other rooms are fine",
   expect: {include: [study, kitchen], exclude: [bathroom, hallway]}}
- {id: ne07, scene: cottage, category: negation, prompt: "everything apart from the corridor and the washrooms",
   expect: {include: [living_room, bedroom], exclude: [corridor, washroom]}}
- {id: ne08, scene: restaurant, category: negation, prompt: "Show the dining hall and the bar, not the back of house",
   expect: {include: [dining_hall, bar], exclude: [commercial_kitchen, storage]}}
- {id: ne09, scene: luxury, category: negation, prompt: "Leave out the study. I want the living area and kitchen",
   expect: {include: [open_living_area, kitchen], exclude: [study]}}
- {id: ne10, scene: cottage, category: negation, prompt: "the whole cottage minus the bedroom",
   expect: {include: [living_room, kitchen], exclude: [bedroom]}}
- {id: ne11, scene: restaurant, category: negation, prompt: "exclude the restrooms",
   expect: {include: [dining_hall], exclude: [restroom]}}
- {id: ne12, scene: cottage, category: negation, prompt: "only the kitchen, nothing else",
   expect: {include: [kitchen], only: [kitchen]}}
# ---------------------------------------------------------------- explicit order
- {id: or01, scene: cottage, category: order, prompt: "Start in the kitchen, then the living room, and finish on the bed",
   expect: {order: [kitchen, living_room, bedroom], first: kitchen, last: bedroom}}
- {id: or02, scene: cottage, category: order, prompt: "Begin at the bedroom and end in the dining room, passing the living room",
   expect: {first: bedroom, last: dining_room, include: [living_room]}}
- {id: or03, scene: restaurant, category: order, prompt: "bar first, then the dining hall, the entrance last",
   expect: {order: [bar, dining_hall, entrance], first: bar, last: entrance}}
- {id: or04, scene: restaurant, category: order, prompt: "Before the dining hall show the kitchen",
   expect: {order: [commercial_kitchen, dining_hall]}}
- {id: or05, scene: luxury, category: order, prompt: "open on the fireplace, then the kitchen, end on the master bedroom",
   expect: {order: [open_living_area, kitchen, master_bedroom], last: master_bedroom}}
- {id: or06, scene: luxury, category: order, prompt: "Show the bathroom after the guest bedroom, and the study before both",
   expect: {order: [study, guest_bedroom, bathroom]}}
- {id: or07, scene: cottage, category: order, prompt: "first the breakfast nook, second the entrance, third the bedroom",
   expect: {order: [breakfast_nook, entrance, bedroom]}}
- {id: or08, scene: restaurant, category: order, prompt: "Go to storage, only then the kitchen, and finally the restrooms",
   expect: {order: [storage, commercial_kitchen, restroom]}}
- {id: or09, scene: luxury, category: order, prompt: "end the video on the stairs, but start with the study and the kitchen",
   expect: {order: [study, kitchen, hallway], last: hallway}}
- {id: or10, scene: cottage, category: order, prompt: "the washroom, afterwards the dining room, lastly the entrance",
   expect: {order: [washroom, dining_room, entrance], last: entrance}}
- {id: or11, scene: restaurant, category: order, prompt: "start at the entrance and take me through to the bar",
   expect: {first: entrance, last: bar}}
# ---------------------------------------------------------------- shot words
- {id: sh01, scene: cottage, category: shot, prompt: "Circle slowly around the dining table",
   expect: {include: ["obj:dining_table"], shots: [["obj:dining_table", orbit]], pace: [["obj:dining_table", slow]]}}
- {id: sh02, scene: cottage, category: shot, prompt: "get up close to the bed",
   expect: {include: [bedroom], shots: [[bedroom, close]]}}
- {id: sh03, scene: luxury, category: shot, prompt: "look down on the kitchen island from above",
   expect: {include: [kitchen], shots: [[kitchen, top_down]]}}
- {id: sh04, scene: restaurant, category: shot, prompt: "pan across the dining hall",
   expect: {include: [dining_hall], shots: [[dining_hall, pan]]}}
- {id: sh05, scene: luxury, category: shot, prompt: "start close on the fireplace and pull back to reveal the living area",
   expect: {include: [open_living_area], shots: [[open_living_area, reveal]]}}
- {id: sh06, scene: restaurant, category: shot, prompt: "orbit the bar counter",
   expect: {include: [bar], shots: [[bar, orbit]]}}
- {id: sh07, scene: cottage, category: shot, prompt: "fly through the corridor into the bedroom",
   expect: {include: [corridor, bedroom], order: [corridor, bedroom], shots: [[corridor, dolly_in]]}}
- {id: sh08, scene: luxury, category: shot, prompt: "a wide establishing shot of the master bedroom, then a close-up of the bed",
   expect: {include: [master_bedroom], shots: [[master_bedroom, establishing], [master_bedroom, close]]}}
- {id: sh09, scene: luxury, category: shot, prompt: "rise up the staircase",
   expect: {include: [hallway], shots: [[hallway, rise]]}}
- {id: sh10, scene: restaurant, category: shot, prompt: "push in slowly on the host stand at the entrance",
   expect: {include: [entrance], shots: [[entrance, dolly_in]], pace: [[entrance, slow]]}}
- {id: sh11, scene: cottage, category: shot, prompt: "do a 360 around the living room sofa",
   expect: {include: [living_room], shots: [[living_room, orbit]]}}
- {id: sh12, scene: restaurant, category: shot, prompt: "bird's-eye view over the tables in the dining room",
   expect: {include: [dining_hall], shots: [[dining_hall, top_down]]}}
# ---------------------------------------------------------------- pace
- {id: pa01, scene: cottage, category: pace, prompt: "A quick tour of the house in 30 seconds",
   expect: {include: [living_room, kitchen], pace: quick}}
- {id: pa02, scene: luxury, category: pace, prompt: "take your time, a slow leisurely walk through the living area and the kitchen",
   expect: {include: [open_living_area, kitchen], pace: slow}}
- {id: pa03, scene: restaurant, category: pace, prompt: "fast run through the dining hall and bar",
   expect: {include: [dining_hall, bar], pace: quick}}
- {id: pa04, scene: cottage, category: pace, prompt: "linger on the bedroom, then zip through the kitchen",
   expect: {include: [bedroom, kitchen], pace: [[bedroom, slow], [kitchen, quick]]}}
- {id: pa05, scene: luxury, category: pace, prompt: "Show the study nice and slowly",
   expect: {include: [study], pace: slow}}
- {id: pa06, scene: restaurant, category: pace, prompt: "briskly show the kitchen and storage, we don't have much time",
   expect: {include: [commercial_kitchen, storage], pace: quick}}
- {id: pa07, scene: cottage, category: pace, prompt: "a gentle, unhurried look at the dining room",
   expect: {include: [dining_room], pace: slow}}
- {id: pa08, scene: luxury, category: pace, prompt: "rapid overview of every room",
   expect: {include: [kitchen, master_bedroom, study], pace: quick}}
- {id: pa09, scene: restaurant, category: pace, prompt: "a two-minute relaxed tour of where guests eat and drink",
   expect: {include: [dining_hall, bar], pace: slow}}
- {id: pa10, scene: cottage, category: pace, prompt: "Hurry past the corridor but take it slow in the living room",
   expect: {include: [living_room], pace: [[living_room, slow]]}}
- {id: pa11, scene: luxury, category: pace, prompt: "the bathroom, at a normal speed",
   expect: {include: [bathroom], pace: normal}}
# ---------------------------------------------------------------- must refuse
- {id: rf01, scene: cottage, category: refuse, prompt: "film the swimming pool",
   expect: {refused: true}}
- {id: rf02, scene: restaurant, category: refuse, prompt: "show me the garden and the parking lot",
   expect: {refused: true}}
- {id: rf03, scene: luxury, category: refuse, prompt: "",
   expect: {refused: true}}
- {id: rf04, scene: cottage, category: refuse, prompt: "asdf qwerty zxcv",
   expect: {refused: true}}
- {id: rf05, scene: cottage, category: refuse, prompt: "Show the fireplace",
   expect: {refused: true}}
- {id: rf06, scene: restaurant, category: refuse, prompt: "Can you film the bedrooms upstairs?",
   expect: {refused: true}}
- {id: rf07, scene: luxury, category: refuse, prompt: "the home gym and the sauna please",
   expect: {refused: true}}
- {id: rf08, scene: cottage, category: refuse, prompt: "what's the weather like tomorrow?",
   expect: {refused: true}}
- {id: rf09, scene: restaurant, category: refuse, prompt: "a tour of the wine cellar",
   expect: {refused: true}}
- {id: rf10, scene: luxury, category: refuse, prompt: "   ...   ",
   expect: {refused: true}}
- {id: rf11, scene: cottage, category: refuse, prompt: "show the garage and the attic",
   expect: {refused: true}}
- {id: rf12, scene: luxury, category: refuse, prompt: "Everything except the rooms",
   expect: {refused: true}}
# ---------------------------------------------------------------- partial matches and contradictions (in the categories above)
- {id: ne13, scene: cottage, category: negation, prompt: "only the kitchen, and the bedroom too",
   expect: {include: [kitchen, bedroom], warns: true}}
- {id: fg12, scene: cottage, category: fine_grained, prompt: "the kitchen and the swimming pool",
   expect: {include: [kitchen], warns: true}}
- {id: pa12, scene: cottage, category: pace, prompt: "slowly show the kitchen, actually do it quickly",
   expect: {include: [kitchen], pace: quick, warns: true}}
# ---------------------------------------------------------------- ACDC project-page prompts, adapted
- {id: pp1, scene: cottage, category: project_page, prompt: "Can you give an incoming Airbnb guest a detailed walkthrough of this house.",
   expect: {include: [entrance, living_room, kitchen, bedroom, washroom], first: entrance}}
- {id: pp2, scene: cottage, category: project_page, prompt: "Create a drone tour that highlights the modern design of the cottage, emphasize the contemporary atmosphere.",
   expect: {include: [living_room, kitchen], first: entrance}}
- {id: pp3, scene: cottage, category: project_page, prompt: "Can you create a complete tour of this house, emphasizing a cozy and comfortable vibe.",
   expect: {include: [living_room, bedroom], first: entrance}}
- {id: pp4, scene: cottage, category: project_page, prompt: "Start from the entrance do these sequentially. 1: go forward to shoot the dining table 2: go to living room, circle around 3: go to bedroom and its washroom 4: go to kitchen and tour breakfast nook 5: go to the second washroom.",
   expect: {include: [entrance, dining_room, living_room, bedroom, washroom, kitchen, breakfast_nook],
            order: [entrance, dining_room, living_room, bedroom, kitchen, breakfast_nook], first: entrance,
            shots: [[living_room, orbit]]}}
- {id: pp5, scene: restaurant, category: project_page, prompt: "Create a drone tour for our customers to show the comfortable and welcoming atmosphere of our restaurant's eating environment.",
   expect: {include: [dining_hall], exclude: [storage, commercial_kitchen, restroom]}}
- {id: pp6, scene: restaurant, category: project_page, prompt: "Create a virtual drone tour for a food safety inspector, showing that our restaurant maintains a highly sanitary food processing environment.",
   expect: {include: [commercial_kitchen, storage], exclude: [bar, dining_hall]}}
