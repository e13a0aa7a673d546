"""Invented towns with many places, each with a proper name and a kind, for the grounding
tests, the latency benchmark and the fuzzing of the English translator.

Every name here is made up for the project.  ``PLACES`` holds (region name, proper name,
kind); :func:`town` gives the first ``n`` of them as region dicts with the description
"Proper Name (kind)", the form town maps use.  Some kinds are shared (three hotels, two
Italian restaurants, two parks ...), so "the hotel" is ambiguous while "the Chinese
restaurant" is not.
"""

from __future__ import annotations

from typing import Any

#: (region name, proper name, kind)
PLACES: list[tuple[str, str, str]] = [
    ("andaz", "Andaz 5th Avenue", "hotel"),
    ("marlow_grand", "Marlow Grand Hotel", "hotel"),
    ("juniper_inn", "Hotel Juniper", "hotel"),
    ("audrey_bakery", "Audrey Bakery & Cafe", "bakery"),
    ("golden_lotus", "Golden Lotus Kitchen", "chinese restaurant"),
    ("trattoria_vesta", "Trattoria Vesta", "italian restaurant"),
    ("nonna_pia", "Nonna Pia Osteria", "italian restaurant"),
    ("baan_siam", "Baan Siam", "thai restaurant"),
    ("kettle_and_crumb", "Kettle and Crumb", "cafe"),
    ("threadline", "Threadline Outfitters", "clothing store"),
    ("stride_shoes", "Stride Shoe Company", "shoe store"),
    ("paper_moon_books", "Paper Moon Books", "bookstore"),
    ("cedar_pharmacy", "Cedar Street Pharmacy", "pharmacy"),
    ("orrin_museum", "Orrin Museum of Natural History", "museum"),
    ("halvard_gallery", "Halvard Gallery", "art gallery"),
    ("westbrook_library", "Westbrook Public Library", "library"),
    ("first_tidewater_bank", "First Tidewater Bank", "bank"),
    ("elm_post_office", "Elm Street Post Office", "post office"),
    ("precinct_nine", "Precinct Nine", "police station"),
    ("engine_house_4", "Engine House 4", "fire station"),
    ("lindqvist_station", "Lindqvist Station", "train station"),
    ("quarry_bus_depot", "Quarry Lane Bus Depot", "bus station"),
    ("fenwick_park", "Fenwick Park", "park"),
    ("oxbow_green", "Oxbow Green", "park"),
    ("pebble_playground", "Pebble Hollow Playground", "playground"),
    ("marsh_elementary", "Marsh Road Elementary", "school"),
    ("kestrel_university", "Kestrel University", "university"),
    ("saint_brannock", "Saint Brannock Hospital", "hospital"),
    ("brightsmile", "Brightsmile Dental", "dentist"),
    ("ironworks_gym", "Ironworks Fitness", "gym"),
    ("lumen_cinema", "Lumen Picture House", "cinema"),
    ("the_gilded_stage", "The Gilded Stage", "theater"),
    ("harrow_market", "Harrow Fresh Market", "supermarket"),
    ("dunmore_grocers", "Dunmore Grocers", "grocery store"),
    ("boltwright", "Boltwright Hardware", "hardware store"),
    ("petal_and_stem", "Petal and Stem", "florist"),
    ("corvin_jewelers", "Corvin Jewelers", "jewelry store"),
    ("the_crooked_oar", "The Crooked Oar", "pub"),
    ("velvet_room", "The Velvet Room", "cocktail bar"),
    ("st_odrans", "St. Odran's Church", "church"),
    ("ridgeview_parking", "Ridgeview Parking Garage", "parking garage"),
    ("sunpeak_fuel", "Sunpeak Fuel", "gas station"),
    ("bubbles_car_wash", "Bubbles Car Wash", "car wash"),
    ("spin_city_laundry", "Spin City Laundromat", "laundromat"),
    ("mane_street_salon", "Mane Street Salon", "hair salon"),
    ("clip_joint", "The Clip Joint", "barber shop"),
    ("wagtail_pets", "Wagtail Pet Supply", "pet store"),
    ("tinker_toys", "Tinker Toy Emporium", "toy store"),
    ("voltage_electronics", "Voltage Electronics", "electronics store"),
    ("oakhaven_furniture", "Oakhaven Furniture", "furniture store"),
    ("frost_and_cone", "Frost and Cone", "ice cream shop"),
    ("slice_republic", "Slice Republic", "pizzeria"),
    ("ember_steakhouse", "Ember Steakhouse", "steakhouse"),
    ("koi_counter", "Koi Counter", "sushi restaurant"),
    ("ravensmoor_zoo", "Ravensmoor Zoo", "zoo"),
    ("tidepool_aquarium", "Tidepool Aquarium", "aquarium"),
    ("corsair_stadium", "Corsair Stadium", "stadium"),
    ("bluewater_pool", "Bluewater Aquatic Center", "swimming pool"),
    ("hollis_community", "Hollis Community Center", "community center"),
    ("town_hall", "Tarrow Town Hall", "city hall"),
    ("tarrow_courthouse", "Tarrow County Courthouse", "courthouse"),
    ("mercer_fountain", "Mercer Fountain", "fountain"),
    ("veterans_obelisk", "Veterans Obelisk", "monument"),
    ("greyfriars_market", "Greyfriars Flea Market", "flea market"),
    ("copper_kettle", "The Copper Kettle", "diner"),
    ("masala_house", "Masala House", "indian restaurant"),
    ("el_toro_rojo", "El Toro Rojo", "mexican restaurant"),
    ("hanok_table", "Hanok Table", "korean restaurant"),
    ("bean_theory", "Bean Theory", "coffee shop"),
    ("alder_vet", "Alder Veterinary Clinic", "veterinarian"),
    ("northgate_mall", "Northgate Mall", "shopping mall"),
    ("quill_stationers", "Quill and Ink", "stationery store"),
    ("ferris_wheel_pier", "Lantern Pier", "pier"),
    ("gulls_rest", "Gull's Rest Motel", "motel"),
    ("harbour_lighthouse", "Old Harbour Lighthouse", "lighthouse"),
    ("birchwood_cemetery", "Birchwood Cemetery", "cemetery"),
    ("seven_oaks_golf", "Seven Oaks Golf Club", "golf course"),
    ("riverside_marina", "Riverside Marina", "marina"),
    ("glasshouse_gardens", "Glasshouse Botanical Gardens", "botanical garden"),
    ("kiln_pottery", "Kiln and Wheel", "pottery studio"),
    ("atlas_travel", "Atlas Travel Agency", "travel agency"),
    ("summit_climbing", "Summit Bouldering Hall", "climbing gym"),
    ("maple_daycare", "Little Maples Daycare", "daycare"),
    ("orchard_winery", "Orchard Hill Winery", "winery"),
    ("brass_monkey_brewery", "Brass Monkey Brewing", "brewery"),
    ("harlow_music", "Harlow Music Exchange", "music store"),
    ("pinnacle_bowling", "Pinnacle Lanes", "bowling alley"),
    ("noodle_bar_umi", "Umi Noodle Bar", "ramen restaurant"),
    ("crescent_mosque", "Crescent Mosque", "mosque"),
    ("beth_shalom", "Beth Shalom Synagogue", "synagogue"),
    ("wrenfield_observatory", "Wrenfield Observatory", "observatory"),
    ("ashgrove_chapel", "Ashgrove Chapel", "church"),
    ("tally_ho_arcade", "Tally Ho Arcade", "arcade"),
    ("plum_tree_tea", "Plum Tree Tea Room", "tea house"),
    ("corner_deli", "Sal's Corner Deli", "deli"),
    ("vireo_hostel", "Vireo Hostel", "hostel"),
    ("galloway_park", "Galloway Park", "park"),
    ("southside_clinic", "Southside Urgent Care", "clinic"),
    ("liberty_printing", "Liberty Print Shop", "print shop"),
]


def town(n: int | None = None) -> list[dict[str, Any]]:
    """The first ``n`` places (all by default) as region dicts with descriptions."""
    rows = PLACES if n is None else PLACES[:n]
    return [{"name": r, "description": f"{p} ({k})"} for r, p, k in rows]


def town_map(n: int | None = None) -> dict[str, Any]:
    """A map (the JSON form ``ltlplan.Map.from_dict`` reads) with the places on a grid of
    1 m squares 1 m apart."""
    regions = []
    for i, reg in enumerate(town(n)):
        x, y = 1.0 + 2.0 * (i % 12), 1.0 + 2.0 * (i // 12)
        regions.append({**reg, "rect": [x, y, x + 1.0, y + 1.0]})
    rows = (len(regions) + 11) // 12
    return {
        "schema_version": 1,
        "workspace": {"rect": [0.0, 0.0, 25.0, 2.0 * rows + 1.0]},
        "start": [0.5, 0.5],
        "regions": regions,
    }
