#!/usr/bin/env python3
"""Derive the `commonsense` block of the reference scenes from Housekeep's human votes.

Housekeep (Kant et al., "Housekeep: Tidying Virtual Households using Commonsense
Reasoning", ECCV 2022, MIT licence, github.com/yashkant/housekeep): ten annotators per
(object category, room) sorted the room's receptacles into correct / misplaced /
implausible. For one (category, room, receptacle):

    score = (n_correct + 0.25 * n_misplaced) / (n_correct + n_misplaced + n_implausible)

A scene object may map to several Housekeep categories and a scene receptacle to several
Housekeep receptacles; the pair's score is then the mean of the per-(category,
receptacle) scores. Pairs with no Housekeep counterpart are curated (CURATED), and a few
mapped pairs whose raw votes contradict food hygiene or fire safety are overridden
(OVERRIDES, raw value kept in provenance). Every pair's source is recorded.

Usage (stdlib only):
    python3 scenes/derive_commonsense.py [--csv PATH] [--print] [--check]

Default: rewrite scenes/kitchen.json and scenes/living_room.json in place (only the
`commonsense` list and `provenance.commonsense` change). --print writes the derived
blocks to stdout instead; --check exits 1 if a scene file is not up to date.
"""

import argparse
import csv
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_CSV = "/work/shared/datasets/housekeep/housekeep_counts_long.csv"
MISPLACED_WEIGHT = 0.25
FORMULA = "score = (n_correct + 0.25*n_misplaced) / (n_correct + n_misplaced + n_implausible); mean over mapped (category, receptacle) pairs; rounded to 3 decimals"

SCENES = {
    "kitchen": {
        "room": "kitchen",
        "objects": {
            "apples": ["apple"],
            "bag_of_potatoes": None,  # no potato / root vegetable category
            "bananas": ["banana"],
            "cracker_box": ["cracker_box"],
            "cutlery": ["fork", "spoon", "knife"],
            "electric_kettle": ["coffeemaker"],  # closest: electric countertop hot-drink appliance
            "reusable_shopping_bags": ["paper_bag"],  # closest: grocery carrier bag
            "spice_jar": ["salt_shaker"],  # closest: table seasoning container
            "surface_cleaner_bottle": ["bleach_cleanser"],
            "tea_towel": ["dishtowel"],
        },
        "receptacles": {
            "fridge_interior": ["fridge"],
            "black_metal_rack": ["shelf"],
            "kitchen_island": ["counter", "table"],  # a counter-height work and eating surface
            "drawers": None,  # Housekeep has no drawer
            "countertop": ["counter"],
            "upper_cupboards": ["top_cabinet"],
            "lower_cabinet": ["bottom_cabinet"],
            "bowl_on_kitchen_island": None,  # no fruit bowl
            "oven_handle_bar": None,  # no hook or rail ("oven" means inside the oven)
        },
    },
    "living_room": {
        "room": "living_room",
        "objects": {
            "blanket": None,  # no blanket / throw category
            "candle": ["candle_holder"],
            "charging_cable": ["electronic_cable"],
            "glasses_case": None,  # no glasses / spectacles category
            "headphones": ["headphones"],
            "legos": ["lego_duplo"],
            "magazine": ["book"],  # closest reading matter
            "notebook": ["book", "folder"],  # paper for reading/writing + stationery
            "puzzle_box": ["puzzle_game"],
            "throw_pillow": ["cushion", "pillow"],
        },
        "receptacles": {
            "sofa": ["sofa"],
            "fireplace_mantle": None,  # no mantle
            "coffee_table": ["coffee_table"],
            "bottom_cupboard_units": ["bottom_cabinet"],
            "console_table": ["console_table"],
            "side_table": ["table"],
            "bottom_shelf_units": ["shelf"],
            "decorative_bowl": None,  # no bowl receptacle
        },
    },
}

# Curated judgement for pairs with no Housekeep counterpart: (score, note or None).
CURATED = {
    "kitchen": {
        ("bag_of_potatoes", "fridge_interior"): (0.3, "too cold and damp for potatoes"),
        ("bag_of_potatoes", "black_metal_rack"): (0.55, "airy but in the light"),
        ("bag_of_potatoes", "kitchen_island"): (0.2, "potatoes sprout in the light"),
        ("bag_of_potatoes", "drawers"): (0.1, None),
        ("bag_of_potatoes", "countertop"): (0.3, "takes up work space"),
        ("bag_of_potatoes", "upper_cupboards"): (0.3, "a heavy bag to lift overhead"),
        ("bag_of_potatoes", "lower_cabinet"): (0.9, "potatoes keep best cool and dark"),
        ("bag_of_potatoes", "bowl_on_kitchen_island"): (0.1, None),
        ("bag_of_potatoes", "oven_handle_bar"): (0.0, None),
        ("apples", "drawers"): (0.15, None),
        ("bananas", "drawers"): (0.15, None),
        ("cracker_box", "drawers"): (0.3, None),
        ("cutlery", "drawers"): (1.0, "where most people keep cutlery"),
        ("electric_kettle", "drawers"): (0.05, None),
        ("reusable_shopping_bags", "drawers"): (0.6, "a common spot for folded bags"),
        ("spice_jar", "drawers"): (0.6, "spice drawers are common"),
        ("surface_cleaner_bottle", "drawers"): (0.2, None),
        ("tea_towel", "drawers"): (0.7, "clean tea towels are kept in a drawer"),
        ("apples", "bowl_on_kitchen_island"): (1.0, "where most people keep fruit"),
        ("bananas", "bowl_on_kitchen_island"): (1.0, "where most people keep fruit"),
        ("cracker_box", "bowl_on_kitchen_island"): (0.2, None),
        ("cutlery", "bowl_on_kitchen_island"): (0.1, None),
        ("electric_kettle", "bowl_on_kitchen_island"): (0.0, None),
        ("reusable_shopping_bags", "bowl_on_kitchen_island"): (0.05, None),
        ("spice_jar", "bowl_on_kitchen_island"): (0.1, None),
        ("surface_cleaner_bottle", "bowl_on_kitchen_island"): (0.0, "never with fruit"),
        ("tea_towel", "bowl_on_kitchen_island"): (0.05, None),
        ("tea_towel", "oven_handle_bar"): (0.9, "a usual place to hang a tea towel"),
        ("apples", "oven_handle_bar"): (0.0, None),
        ("bananas", "oven_handle_bar"): (0.0, None),
        ("cracker_box", "oven_handle_bar"): (0.0, None),
        ("cutlery", "oven_handle_bar"): (0.0, None),
        ("electric_kettle", "oven_handle_bar"): (0.0, None),
        ("reusable_shopping_bags", "oven_handle_bar"): (0.1, None),
        ("spice_jar", "oven_handle_bar"): (0.0, None),
        ("surface_cleaner_bottle", "oven_handle_bar"): (0.0, None),
    },
    "living_room": {
        ("blanket", "sofa"): (0.9, "where most people keep a throw"),
        ("blanket", "fireplace_mantle"): (0.0, None),
        ("blanket", "coffee_table"): (0.3, None),
        ("blanket", "bottom_cupboard_units"): (0.7, "stored away when not in use"),
        ("blanket", "console_table"): (0.15, None),
        ("blanket", "side_table"): (0.2, None),
        ("blanket", "bottom_shelf_units"): (0.5, None),
        ("blanket", "decorative_bowl"): (0.0, None),
        ("glasses_case", "sofa"): (0.35, "easy to sit on"),
        ("glasses_case", "fireplace_mantle"): (0.3, None),
        ("glasses_case", "coffee_table"): (0.7, None),
        ("glasses_case", "bottom_cupboard_units"): (0.3, None),
        ("glasses_case", "console_table"): (0.5, None),
        ("glasses_case", "side_table"): (0.9, "next to the reading seat"),
        ("glasses_case", "bottom_shelf_units"): (0.3, None),
        ("glasses_case", "decorative_bowl"): (0.5, None),
        ("candle", "fireplace_mantle"): (0.9, "a classic place to display candles"),
        ("charging_cable", "fireplace_mantle"): (0.1, None),
        ("headphones", "fireplace_mantle"): (0.2, None),
        ("legos", "fireplace_mantle"): (0.05, None),
        ("magazine", "fireplace_mantle"): (0.2, None),
        ("notebook", "fireplace_mantle"): (0.2, None),
        ("puzzle_box", "fireplace_mantle"): (0.1, None),
        ("throw_pillow", "fireplace_mantle"): (0.0, None),
        ("candle", "decorative_bowl"): (0.4, None),
        ("charging_cable", "decorative_bowl"): (0.5, "a catch-all bowl"),
        ("headphones", "decorative_bowl"): (0.3, None),
        ("legos", "decorative_bowl"): (0.1, None),
        ("magazine", "decorative_bowl"): (0.0, None),
        ("notebook", "decorative_bowl"): (0.1, None),
        ("puzzle_box", "decorative_bowl"): (0.0, None),
        ("throw_pillow", "decorative_bowl"): (0.0, None),
    },
}

# Mapped pairs whose raw votes contradict food hygiene or fire safety: (score, note, reason).
OVERRIDES = {
    "kitchen": {
        ("surface_cleaner_bottle", "fridge_interior"): (0.02, "chemicals are never kept with food", "hygiene: cleaning chemical in the food store (raw votes 4/2/4 are noise)"),
    },
    "living_room": {
        ("candle", "sofa"): (0.05, "a fire risk on upholstery", "fire safety: candle on the sofa"),
    },
}

# Short evidence notes for notable mapped pairs (the score itself comes from the votes).
NOTES = {
    "kitchen": {
        ("apples", "fridge_interior"): "keeps fruit fresh",
        ("bananas", "countertop"): "bananas ripen at room temperature",
        ("cracker_box", "upper_cupboards"): "dry food goes in a cupboard",
        ("cracker_box", "fridge_interior"): "dry food does not need chilling",
        ("electric_kettle", "countertop"): "a countertop appliance",
        ("electric_kettle", "fridge_interior"): "an appliance, not food",
        ("spice_jar", "countertop"): "handy while cooking",
        ("spice_jar", "upper_cupboards"): "dry food goes in a cupboard",
        ("surface_cleaner_bottle", "lower_cabinet"): "away from food",
        ("cutlery", "fridge_interior"): "not food",
        ("reusable_shopping_bags", "fridge_interior"): "not food",
    },
    "living_room": {
        ("throw_pillow", "sofa"): "where cushions belong",
        ("candle", "coffee_table"): "a common place for a candle",
        ("charging_cable", "bottom_cupboard_units"): "tidied away out of sight",
        ("headphones", "console_table"): "grabbed on the way out",
        ("legos", "bottom_shelf_units"): "toys kept where children reach",
        ("legos", "coffee_table"): "toys left out",
        ("magazine", "coffee_table"): "reading matter by the sofa",
        ("puzzle_box", "bottom_cupboard_units"): "games are put away",
    },
}


def load_votes(path):
    votes = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["object"], row["room"], row["receptacle"])
            votes[key] = (int(row["n_correct"]), int(row["n_misplaced"]), int(row["n_implausible"]))
    return votes


def vote_score(counts):
    c, m, i = counts
    total = c + m + i
    if total == 0:
        raise ValueError("no votes")
    return (c + MISPLACED_WEIGHT * m) / total


def derive(scene_id, votes):
    spec = SCENES[scene_id]
    room = spec["room"]
    curated = CURATED[scene_id]
    overrides = OVERRIDES[scene_id]
    notes = NOTES[scene_id]
    rows, curated_pairs, override_log = [], [], []
    for oid, cats in spec["objects"].items():
        for rid, recs in spec["receptacles"].items():
            key = (oid, rid)
            note = None
            if cats is None or recs is None:
                if key not in curated:
                    raise SystemExit(f"{scene_id}: ({oid}, {rid}) has no Housekeep mapping and no curated score")
                score, note = curated[key]
                curated_pairs.append(f"{oid}|{rid}")
            else:
                if key in curated:
                    raise SystemExit(f"{scene_id}: ({oid}, {rid}) is both mapped and curated")
                parts = []
                for cat in cats:
                    for rec in recs:
                        k = (cat, room, rec)
                        if k not in votes:
                            raise SystemExit(f"{scene_id}: Housekeep has no row for {k}")
                        parts.append(vote_score(votes[k]))
                score = sum(parts) / len(parts)
                if key in overrides:
                    new, note, reason = overrides[key]
                    override_log.append({"pair": f"{oid}|{rid}", "raw": round(score, 3), "score": new, "reason": reason})
                    score = new
                else:
                    note = notes.get(key)
            row = {"object": oid, "receptacle": rid, "score": round(score, 3)}
            if note:
                row["note"] = note
            rows.append(row)
    for key in list(notes) + list(overrides) + list(curated):
        if key[0] not in spec["objects"] or key[1] not in spec["receptacles"]:
            raise SystemExit(f"{scene_id}: table entry for unknown pair {key}")
    provenance = {
        "source": "housekeep-human-votes+curated",
        "dataset": "Housekeep (Kant et al., ECCV 2022, MIT licence), cos_eor/scripts/orm/amt_data/data.npy flattened to housekeep_counts_long.csv",
        "room": room,
        "method": FORMULA,
        "mapping": {
            "objects": {k: v if v is not None else "curated" for k, v in spec["objects"].items()},
            "receptacles": {k: v if v is not None else "curated" for k, v in spec["receptacles"].items()},
        },
        "curated": curated_pairs,
        "curated_method": "author judgement of ordinary household practice for pairs with no Housekeep object category or receptacle",
        "overrides": override_log,
        "script": "scenes/derive_commonsense.py",
    }
    return rows, provenance


def fmt(value, indent=0):
    """Pretty JSON: containers that fit in ~110 characters stay on one line."""
    flat = json.dumps(value, ensure_ascii=False)
    if len(flat) + indent <= 130 or not isinstance(value, (list, dict)) or not value:
        return flat
    pad = " " * (indent + 2)
    if isinstance(value, list):
        items = [pad + fmt(v, indent + 2) for v in value]
        return "[\n" + ",\n".join(items) + "\n" + " " * indent + "]"
    items = [pad + json.dumps(k) + ": " + fmt(v, indent + 2) for k, v in value.items()]
    return "{\n" + ",\n".join(items) + "\n" + " " * indent + "}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--csv", default=os.environ.get("HOUSEKEEP_CSV", DEFAULT_CSV))
    ap.add_argument("--print", action="store_true", help="print the derived blocks instead of writing")
    ap.add_argument("--check", action="store_true", help="exit 1 if a scene file is out of date")
    args = ap.parse_args()
    votes = load_votes(args.csv)
    stale = False
    for scene_id in SCENES:
        rows, prov = derive(scene_id, votes)
        if args.print:
            print(fmt({"scene": scene_id, "commonsense": rows, "provenance.commonsense": prov}))
            continue
        path = os.path.join(HERE, f"{scene_id}.json")
        with open(path) as f:
            text = f.read()
        scene = json.loads(text)
        scene["commonsense"] = rows
        scene.setdefault("provenance", {})["commonsense"] = prov
        out = fmt(scene) + "\n"
        if args.check:
            if out != text:
                print(f"{path}: out of date; run scenes/derive_commonsense.py", file=sys.stderr)
                stale = True
        elif out != text:
            with open(path, "w") as f:
                f.write(out)
            print(f"updated {path}: {len(rows)} commonsense scores, {len(prov['curated'])} curated, {len(prov['overrides'])} overridden")
    sys.exit(1 if stale else 0)


if __name__ == "__main__":
    main()
