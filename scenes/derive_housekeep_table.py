#!/usr/bin/env python3
"""Derive `scenes/housekeep_priors.tsv`: how appropriate each kind of receptacle is for
each Housekeep object category, over all the rooms it was asked about.

Housekeep (Kant et al., "Housekeep: Tidying Virtual Households using Commonsense
Reasoning", ECCV 2022, MIT licence, github.com/yashkant/housekeep): ten annotators per
(object category, room) sorted the room's receptacles into correct / misplaced /
implausible. A names-only scene has no room type, so for one (category, receptacle kind)
the votes of every room that has that kind of receptacle are pooled:

    score = sum(n_correct + 0.25 * n_misplaced) / sum(n_correct + n_misplaced + n_implausible)

whereto reads the table (compiled into the binary) for the commonsense priors of
names-only scenes whose object and receptacle names map onto these categories and kinds
(see docs/learning.md). Usage (stdlib only):

    python3 scenes/derive_housekeep_table.py [--csv PATH] [--check]
"""

import argparse
import collections
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_CSV = "/work/shared/datasets/housekeep/housekeep_counts_long.csv"
OUT = os.path.join(HERE, "housekeep_priors.tsv")
MISPLACED_WEIGHT = 0.25


def table(csv_path):
    num = collections.defaultdict(float)
    den = collections.defaultdict(float)
    with open(csv_path, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["object"], row["receptacle"])
            c, m, i = (int(row[k]) for k in ("n_correct", "n_misplaced", "n_implausible"))
            num[key] += c + MISPLACED_WEIGHT * m
            den[key] += c + m + i
    lines = [
        "# Housekeep (Kant et al., ECCV 2022, MIT): pooled over rooms, "
        "score = sum(n_correct + 0.25*n_misplaced) / sum(n); object\treceptacle\tscore\tn"
    ]
    for (obj, rec) in sorted(num):
        n = den[(obj, rec)]
        if n > 0:
            lines.append(f"{obj}\t{rec}\t{num[(obj, rec)] / n:.3f}\t{int(n)}")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--csv", default=DEFAULT_CSV)
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    text = table(a.csv)
    if a.check:
        with open(OUT) as f:
            sys.exit(0 if f.read() == text else 1)
    with open(OUT, "w") as f:
        f.write(text)
    print(f"wrote {OUT} ({text.count(chr(10)) - 1} rows)")


if __name__ == "__main__":
    main()
