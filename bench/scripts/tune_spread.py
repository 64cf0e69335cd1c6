#!/usr/bin/env python3
"""The tuning's own spread: every family tuned with several optimiser seeds (same training
plants, budget and objective), each seed's gains judged on the same held-out plants.

    make tune-spread     # runs the tunings and the sweeps, then this script

    bench/scripts/tune_spread.py OUT.csv SEED=SWEEP_DIR [SEED=SWEEP_DIR ...]

SWEEP_DIR is a `hydroarc sweep` of every family with that optimiser seed's gains. Writes, per
family, the range over the seeds of its failing plants, median μ and median M (and their
median), the file the report reads (bench/configs/tuning_spread.csv), and prints it as a table.
A family's rows are the controllers of the sweep (DRC runs ARC's gains of the same seed).
"""
import csv
import statistics
import sys

from heldout import summarise


def main(out, pairs):
    per = {}  # controller -> [(seed, plants, failing, median μ, median M)]
    for pair in pairs:
        seed, directory = pair.split("=", 1)
        for c, n, k, _ub, med_m, _p95, _failed, med_mu, _cyc in summarise(directory):
            per.setdefault(c, []).append((int(seed), n, k, med_mu, med_m))
    header = ["controller", "seeds", "plants", "failing_min", "failing_max", "median_mu_min_rad",
              "median_mu_median_rad", "median_mu_max_rad", "median_M_min_rad", "median_M_median_rad",
              "median_M_max_rad", "optimiser_seeds"]
    rows = []
    for c, v in per.items():
        fail = [x[2] for x in v]
        mu = [x[3] for x in v]
        m = [x[4] for x in v]
        rows.append([c, len(v), v[0][1], min(fail), max(fail), min(mu), statistics.median(mu), max(mu),
                     min(m), statistics.median(m), max(m), " ".join(str(x[0]) for x in v)])
    with open(out + ".partial", "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            w.writerow([f"{x:.6g}" if isinstance(x, float) else x for x in r])
    import os
    os.replace(out + ".partial", out)
    print("| controller | seeds | failing plants (of %d) | median μ, rad: median [range] | median M, rad: median [range] |"
          % rows[0][2])
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[3]}-{r[4]} | {r[6]:.3g} [{r[5]:.3g}, {r[7]:.3g}] | "
              f"{r[9]:.3g} [{r[8]:.3g}, {r[10]:.3g}] |")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit("usage: tune_spread.py OUT.csv SEED=SWEEP_DIR [SEED=SWEEP_DIR ...]")
    main(sys.argv[1], sys.argv[2:])
