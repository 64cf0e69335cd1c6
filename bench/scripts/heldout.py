#!/usr/bin/env python3
"""Judge gains on held-out plants: one row per controller of each sweep directory given.

    build/bin/hydroarc sweep --plants 500 --seed 2037 --out results/heldout/new --config bench/configs/population_tuned.toml
    build/bin/hydroarc sweep --plants 500 --seed 2037 --out results/heldout/old
    bench/scripts/heldout.py results/heldout/old results/heldout/new

A plant *fails* for a controller if one of its four runs diverged or has M > 5e-3 rad; it
*cycles* if one of its runs holds a limit cycle (the population tuning's objective counts
that as a failure too; the paper's bound does not, so it is a column of its own). The
failure rate gets its one-sided 99 % Clopper-Pearson upper bound (the scenario-theory form of
"M <= 5e-3 rad in all four sets holds on at least 1 - p of such plants, with 99 % confidence").
"""
import csv
import math
import sys
from collections import defaultdict

BOUND = 5e-3


def binom_cdf(k, n, p):
    if p <= 0:
        return 1.0
    if p >= 1:
        return 1.0 if k >= n else 0.0
    total = 0.0
    for i in range(k + 1):
        total += math.exp(math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1)
                          + i * math.log(p) + (n - i) * math.log1p(-p))
    return total


def clopper_pearson_upper(k, n, confidence=0.99):
    """The p with P(X <= k | n, p) = 1 - confidence (k = n: 1)."""
    if k >= n:
        return 1.0
    lo, hi = 0.0, 1.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if binom_cdf(k, n, mid) > 1 - confidence:
            lo = mid
        else:
            hi = mid
    return hi


def quantile(v, q):
    v = sorted(v)
    if not v:
        return float("nan")
    x = q * (len(v) - 1)
    i = int(math.floor(x))
    j = min(i + 1, len(v) - 1)
    return v[i] + (x - i) * (v[j] - v[i])


def summarise(directory):
    runs = defaultdict(lambda: defaultdict(dict))  # controller -> plant -> set -> (M, ok)
    mus = defaultdict(list)  # controller -> μ of every run that ended ok
    cycling = defaultdict(set)  # controller -> plants with a run holding a limit cycle
    with open(f"{directory}/runs.csv") as f:
        for r in csv.DictReader(f):
            runs[r["controller"]][int(r["plant"])][int(r["set"])] = (float(r["max_rad"]), r["status"] == "ok")
            if r["status"] == "ok":
                mus[r["controller"]].append(float(r["mu_rad"]))
            if r["limit_cycle"] in ("1", "true"):
                cycling[r["controller"]].add(int(r["plant"]))
    rows = []
    for controller, plants in runs.items():
        n = len(plants)
        failed = [p for p, sets in plants.items()
                  if any((not ok) or m > BOUND for m, ok in sets.values())]
        all_m = [m for sets in plants.values() for m, ok in sets.values() if ok]
        p95 = [quantile([sets[s][0] for sets in plants.values() if s in sets and sets[s][1]], 0.95)
               for s in (1, 2, 3, 4)]
        rows.append((controller, n, len(failed), clopper_pearson_upper(len(failed), n),
                     quantile(all_m, 0.5), p95, sorted(failed), quantile(mus[controller], 0.5),
                     len(cycling[controller])))
    return rows


def main(dirs):
    print("| sweep | controller | plants | failing | rate | 99% CP bound | cycling | median μ | median M | p95 M set 1 | set 2 | set 3 | set 4 | first failing plants |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for d in dirs:
        for c, n, k, ub, med, p95, failed, med_mu, cyc in summarise(d):
            print(f"| {d} | {c} | {n} | {k} | {100 * k / n:.1f}% | {100 * ub:.2f}% | {cyc} | {med_mu:.3g} | {med:.3g} | "
                  + " | ".join(f"{x:.3g}" for x in p95) + f" | {', '.join(map(str, failed[:10]))} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: heldout.py SWEEP_DIR [SWEEP_DIR ...]")
    main(sys.argv[1:])
