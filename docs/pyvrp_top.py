#!/usr/bin/env python3
"""PyVRP (PyPI `pyvrp`, a hybrid genetic search) on Chao's team-orienteering files, for
docs/SEARCH.md's comparison at equal time limits.

The TOP as PyVRP's prize-collecting VRP: the first node is the start depot and the last
the end depot; every other node an optional client whose prize is its score times one more than the
fleet's whole distance limit (so a unit of score outweighs any distance); `m` vehicles
whose `max_distance` is `tmax`. PyVRP's least cost is then the most score it finds, the
shortest way. PyVRP takes whole distances, so distances are scaled by SCALE and rounded
up, and the limit rounded down: a route PyVRP accepts is within `tmax` in true distance
(the reduction can only lose score).

Measured while choosing the reduction, on p4.3: with no distance cost, PyVRP had no
guide to short routes (mean gap 15.7 % at 1 s); with prizes of 10^7 a unit of score, its
penalty on excess distance stayed too small beside them (its best plan of p4.3.c after
1 s flew 1.9 times the fleet's limit, infeasible).

Usage: python3 docs/pyvrp_top.py DIR SECONDS[,SECONDS...] (DIR with *.txt and bks.csv)
"""

import csv
import math
import pathlib
import sys
import time

import pyvrp
from pyvrp.stop import MaxRuntime

SCALE = 100


def read_top(path):
    lines = [l.split() for l in path.read_text().splitlines() if l.strip()]
    n, m, tmax = int(lines[0][1]), int(lines[1][1]), float(lines[2][1])
    nodes = [(float(x), float(y), float(s)) for x, y, s in lines[3 : 3 + n]]
    return m, tmax, nodes


def solve(path, seconds):
    m, tmax, nodes = read_top(path)
    # A unit of score outweighs all the fleet's distance.
    big = m * math.ceil(tmax * SCALE) + 1
    model = pyvrp.Model()
    locations = [model.add_location(x=x, y=y) for (x, y, _) in nodes]
    start = model.add_depot(locations[0])
    end = model.add_depot(locations[-1])
    for loc, (_, _, s) in zip(locations[1:-1], nodes[1:-1]):
        model.add_client(loc, prize=int(round(s * big)), required=False)
    model.add_vehicle_type(
        num_available=m,
        start_depot=start,
        end_depot=end,
        max_distance=int(math.floor(tmax * SCALE)),
    )
    for a, (xa, ya, _) in zip(locations, nodes):
        for b, (xb, yb, _) in zip(locations, nodes):
            if a is not b:
                d = math.ceil(math.hypot(xa - xb, ya - yb) * SCALE)
                model.add_edge(a, b, distance=d, duration=0)
    began = time.perf_counter()
    result = model.solve(stop=MaxRuntime(seconds), seed=1, display=False)
    elapsed = time.perf_counter() - began
    best = result.best
    # Collected prizes, in scores (each prize a whole multiple of `big`).
    score = best.prizes() / big
    return score if best.is_feasible() else float("nan"), elapsed


def main():
    folder = pathlib.Path(sys.argv[1])
    limits = [float(s) for s in sys.argv[2].split(",")]
    bks = {r["instance"]: float(r["best_known_score"]) for r in csv.DictReader(open(folder / "bks.csv"))}
    files = sorted(folder.glob("*.txt"))
    head = "| Instance | BKS |" + "".join(f" PyVRP@{s:g}s Score | Gap (%) |" for s in limits)
    print(head)
    print("|---|---:|" + "---:|---:|" * len(limits))
    gaps = {s: [] for s in limits}
    for path in files:
        name = path.stem
        row = f"| {name} | {bks[name]:g} |"
        for s in limits:
            score, _ = solve(path, s)
            gap = 100.0 * (bks[name] - score) / bks[name]
            gaps[s].append(gap)
            row += f" {score:g} | {gap:.2f} |"
        print(row, flush=True)
    print("| **Mean gap** | |" + "".join(f" | {sum(g) / len(g):.2f} |" for g in gaps.values()))


if __name__ == "__main__":
    main()
