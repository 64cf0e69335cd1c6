#!/usr/bin/env python3
"""How much of each family's M is the spool's dead band: per sweep directory, the median M of
the fifth of plants with the largest drawn overlap against the fifth with the smallest
(overlap_fifths.csv, which `hydroarc sweep` writes), and the failing plants with their
one-sided 99 % Clopper-Pearson bound (heldout.py).

    make dead-band       # the four sweeps (with and without the inverse, on the shipped
                         # overlap range and on the range of before issue 37), then this script

    bench/scripts/dead_band.py [--reference REF_DIR] LABEL=SWEEP_DIR [LABEL=SWEEP_DIR ...]

REF_DIR, a sweep of other gains (e.g. those of before issue 37), gives each family's one-sided
99 % bound on its failure rate; a failing count above that rate is marked with a !.
Prints one markdown table; a ratio outside [1/1.3, 1.3] (issue 37's bar, read both ways: a
fixed inverse that over-compensates small overlaps makes the top fifth the better one) is
marked with a *.
"""
import csv
import sys

from heldout import summarise

BAR = 1.3


def fifths(directory):
    path = f"{directory}/overlap_fifths.csv"
    try:
        f = open(path)
    except OSError as e:
        sys.exit(f"dead_band.py: {path}: {e.strerror} (a sweep that drew the overlap writes it: "
                 "plant.valve_imperfections.overlap in its ranges)")
    with f:
        return {r["controller"]: (float(r["ratio"]), int(r["plants_per_fifth"])) for r in csv.DictReader(f)}


def main(args):
    reference = {}
    if args[0] == "--reference":
        reference = {r[0]: r[3] for r in summarise(args[1])}
        args = args[2:]
    columns = [p.split("=", 1) for p in args]
    data = [(label, fifths(d), {r[0]: r for r in summarise(d)}) for label, d in columns]
    controllers = list(data[0][2])
    print("| family | " + " | ".join(f"{label}: top/bottom fifth | {label}: failing (99 % bound)" for label, _, _ in data) + " |")
    print("|---" * (1 + 2 * len(data)) + "|")
    for c in controllers:
        cells = []
        for _label, fifth, rows in data:
            ratio, _n = fifth.get(c, (float("nan"), 0))
            r = rows.get(c)
            cells.append(f"{ratio:.2f}×{'' if 1 / BAR <= ratio <= BAR else ' *'}")
            above = r and c in reference and r[2] > reference[c] * r[1]
            cells.append(f"{r[2]} of {r[1]} ({100 * r[3]:.2f} %){' !' if above else ''}" if r else "-")
        print(f"| {c} | " + " | ".join(cells) + " |")
    print(f"\n(* outside [{1 / BAR:.2f}, {BAR}]×; a fifth is {data[0][1][controllers[0]][1]} plants"
          + ("; ! more failing plants than the reference's 99 % bound: " +
             ", ".join(f"{c} {100 * b:.2f} %" for c, b in reference.items()) if reference else "") + ")")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
