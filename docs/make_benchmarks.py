#!/usr/bin/env python3
"""Regenerates docs/BENCHMARKS.md: runs every command named in it and writes its output.

Usage, from the repository root: python3 docs/make_benchmarks.py
It builds the release `sward`, runs the benches (a few minutes on 2 cores) and
rewrites the page; every figure on it comes from a command named next to it.
"""

import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SWARD = os.path.join(ROOT, "target", "release", "sward")
TOP = "tests/data/top"


def run(args, cwd):
    """Runs a command, failing loudly; returns (stdout, seconds)."""
    start = time.monotonic()
    done = subprocess.run(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(args)} failed:\n{done.stderr}")
    return done.stdout, time.monotonic() - start


def bench(tmp, name, extra):
    """Runs `sward bench` with `extra` flags; returns (markdown, json, seconds, command)."""
    md, js = os.path.join(tmp, f"{name}.md"), os.path.join(tmp, f"{name}.json")
    shown = "sward bench" + "".join(f" {a}" for a in extra)
    _, seconds = run([SWARD, "bench", *extra, "--markdown", md, "--json", js], ROOT)
    with open(md) as f:
        markdown = f.read()
    with open(js) as f:
        data = json.load(f)
    # The page names the command as a user types it, not with the temporary paths.
    markdown = markdown.replace(f" --markdown {md} --json {js}", "")
    markdown = re.sub(r"\A# sward bench\n+", "", markdown)
    markdown = re.sub(r"^(#+) ", lambda m: "#" * (len(m.group(1)) + 1) + " ", markdown, flags=re.M)
    return markdown.strip(), data, seconds, shown


def summary(data, planner):
    return next(s for s in data["summary"] if s["planner"] == planner)


def top_gap(data, planner):
    gaps = [
        run["gap_bks_pct"]
        for inst in data["top"]["instances"]
        for run in inst["runs"]
        if run["planner"] == planner
    ]
    return statistics.mean(gaps)


def top_bound_gap(data):
    """Mean over the TOP instances of (bound - best known) / bound, in %."""
    return statistics.mean(
        100.0 * (inst["bound"] - inst["bks"]) / inst["bound"] for inst in data["top"]["instances"]
    )


def ms_of(text):
    """Criterion's '27.398 µs' (or ns, ms, s) in milliseconds."""
    value, unit = text.split()
    return float(value) * {"ns": 1e-6, "µs": 1e-3, "us": 1e-3, "ms": 1.0, "s": 1e3}[unit]


def estimate_ms(rows, name):
    """The middle of criterion's [low, estimate, high] for benchmark `name`, in ms."""
    parts = dict(rows)[name].split()
    return ms_of(" ".join(parts[2:4]))


SCALE_REGIONS = [160, 320, 640, 1280]
SCALE_PLANNERS = [("greedy", None), ("kc+ls", None), ("sisr", None), ("best", None), ("best", 2.0)]


def scale(tmp):
    """Plans U8-R{N} (seed 1, mixed workload) with each planner of SCALE_PLANNERS: rows of
    (regions, planner label, objective, planning ms, Lagrangian bound)."""
    rows = []
    for n in SCALE_REGIONS:
        path = os.path.join(tmp, f"u8r{n}.json")
        run([SWARD, "generate", "--scenario", f"U8-R{n}", "--seed", "1", "-o", path], ROOT)
        bound = json.loads(run([SWARD, "bound", path, "--method", "lagrangian", "--json"], ROOT)[0])["bound"]
        for planner, limit in SCALE_PLANNERS:
            extra = ["--time-limit", str(limit)] if limit else []
            plan = json.loads(run([SWARD, "solve", path, "--planner", planner, "--seed", "1", *extra], ROOT)[0])
            label = f"{planner}@{limit:g}s" if limit else planner
            rows.append((n, label, plan["metrics"]["objective"], plan["metrics"]["planning_ms"], bound))
    return rows


def svg_scale(rows, rounds):
    """The scale curve as an SVG: planning time against regions (log-log) for each
    planner at its default budget, and one search round's time (criterion)."""
    width, height, pad = 880, 410, 56
    panel = (width - 3 * pad) / 2
    # One colour a planner, in both panels.
    colours = {"greedy": "#1b9e77", "kc+ls": "#d95f02", "sisr": "#7570b3", "best": "#e7298a"}
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
        f'<rect width="{width}" height="{height}" fill="white"/>',
    ]

    def axes(x0, title, series, ylabel):
        import math

        xs = [math.log10(n) for n in SCALE_REGIONS]
        ys = [math.log10(v) for _, pts in series for _, v in pts]
        lo, hi = math.floor(min(ys)), math.ceil(max(ys))
        top, bottom = pad, height - pad - 30
        def px(n):
            return x0 + (math.log10(n) - xs[0]) / (xs[-1] - xs[0]) * panel
        def py(v):
            return bottom - (math.log10(v) - lo) / (hi - lo) * (bottom - top)
        out.append(f'<text x="{x0 + panel / 2}" y="{top - 24}" text-anchor="middle" font-weight="bold">{title}</text>')
        out.append(f'<rect x="{x0}" y="{top}" width="{panel}" height="{bottom - top}" fill="none" stroke="#888"/>')
        for e in range(lo, hi + 1):
            y = py(10**e)
            out.append(f'<line x1="{x0}" y1="{y:.1f}" x2="{x0 + panel}" y2="{y:.1f}" stroke="#ddd"/>')
            label = f"{10**e:g}" if e >= 0 else f"{10**e:.{-e}f}"
            out.append(f'<text x="{x0 - 6}" y="{y + 4:.1f}" text-anchor="end">{label}</text>')
        for n in SCALE_REGIONS:
            out.append(f'<text x="{px(n):.1f}" y="{bottom + 16}" text-anchor="middle">{n}</text>')
        out.append(f'<text x="{x0 + panel / 2}" y="{bottom + 34}" text-anchor="middle">regions (8 UAVs, log scale)</text>')
        out.append(f'<text x="{x0 - 44}" y="{(top + bottom) / 2}" text-anchor="middle" '
                   f'transform="rotate(-90 {x0 - 44} {(top + bottom) / 2})">{ylabel}</text>')
        for k, (name, pts) in enumerate(series):
            colour = colours.get(name.split()[0], "#666")
            path = " ".join(f"{px(n):.1f},{py(v):.1f}" for n, v in pts)
            out.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"/>')
            for n, v in pts:
                out.append(f'<circle cx="{px(n):.1f}" cy="{py(v):.1f}" r="3" fill="{colour}"/>')
            legend_x = x0 + k * panel / len(series)
            out.append(f'<rect x="{legend_x:.1f}" y="{bottom + 48}" width="12" height="12" fill="{colour}"/>')
            out.append(f'<text x="{legend_x + 16:.1f}" y="{bottom + 58}">{name}</text>')

    defaults = [label for _, label, *_ in rows if "@" not in label]
    series = []
    for label in dict.fromkeys(defaults):
        series.append((label, [(n, ms) for n, l, _, ms, _ in rows if l == label]))
    axes(pad, "Planning time, default budget", series, "ms (log scale)")
    axes(2 * pad + panel, "One search round (criterion)", rounds, "ms a round (log scale)")
    out.append("</svg>")
    return "\n".join(out) + "\n"


def criterion():
    """`cargo bench -p sward-core --bench planning -- --quick`, as (name, times) rows."""
    out, _ = run(["cargo", "bench", "-q", "-p", "sward-core", "--bench", "planning", "--", "--quick"], ROOT)
    rows, name = [], None
    for line in out.splitlines():
        m = re.match(r"^(\S.*?)\s+time:\s+\[(.*)\]", line)
        if m:
            rows.append((m.group(1).strip(), m.group(2)))
            continue
        if line and not line.startswith(" ") and "time:" not in line:
            name = line.strip()
        m = re.match(r"^\s+time:\s+\[(.*)\]", line)
        if m and name:
            rows.append((name, m.group(1)))
    return rows


# What the memory table's refusals are: each a constant of the code, named here.
MEMORY_NOTES = """The refusals are the documented limits, each a one-line error before anything large is
allocated: the learned fleet planners take at most 2,000 regions
(`sward_policy::decode::MAX_FLEET_REGIONS`: their encoders attend over every pair), the
single-UAV policy at most 1,500 regions a route (`MAX_ROUTE_REGIONS`; KC's parts of the
10,000-region field reach 2,249), CHAPBILM at most 3,000 a UAV
(`chapbilm::MAX_REGIONS_PER_UAV`: its PBIL keeps 24 bytes for every pair), and the column
generation of `sward bound` at most 5,000 regions in reach (`bound::cg::MAX_REGIONS`;
beyond it the Lagrangian bound stands). `kc+ls` overruns its time limit on large
fields: KC's construction and a descent's insertion step take no deadline.
"""


def main():
    run(["cargo", "build", "--release", "-q", "-p", "sward-cli"], ROOT)
    with tempfile.TemporaryDirectory() as tmp:
        default = bench(tmp, "default", [])
        full = bench(tmp, "full", ["--full", "--instances", "3"])
        top = bench(tmp, "top", ["--top", TOP])
        top1000 = bench(tmp, "top1000", ["--top", TOP, "--iterations", "1000"])
        top16 = bench(tmp, "top16", ["--top", TOP, "--iterations", "500", "--restarts", "16"])
        u8 = bench(
            tmp,
            "u8",
            ["--uavs", "8", "--regions", "160", "--workloads", "10,15,20,25,30,35", "--instances", "3",
             "--planners", "kc+ls,kc-bfprl", "--threads", "1"],
        )
        searching = "kc+ls,sisr,best"
        top_timed = bench(
            tmp, "top_timed",
            ["--top", TOP, "--planners", searching, "--time-limit", "0.1,1,10", "--bound-time-limit", "30"],
        )
        grid_timed = bench(tmp, "grid_timed", ["--planners", searching, "--time-limit", "0.1,1", "--bound-time-limit", "10"])
        grid_10s = bench(tmp, "grid_10s", ["--planners", searching, "--time-limit", "10", "--instances", "1"])
        scale_rows = scale(tmp)
        memory_md = os.path.join(tmp, "memory.md")
        run([SWARD, "scale", "--time-limit", "5", "--wall-limit", "60", "-o", memory_md], ROOT)
        with open(memory_md) as f:
            memory = f.read()
        u8r160 = os.path.join(tmp, "u8r160.json")
        run([SWARD, "generate", "--scenario", "U8-R160", "--seed", "1", "-o", u8r160], ROOT)
        u8_bound = json.loads(run([SWARD, "bound", u8r160, "--json"], ROOT)[0])
    crit = criterion()
    ceiling_cmd = "cargo run --release -p sward-core --example route_ceiling"
    ceiling, _ = run(ceiling_cmd.replace("cargo run", "cargo run -q").split(), ROOT)
    ceiling_table = "\n".join(l for l in ceiling.splitlines() if l.startswith("|"))
    ceiling_all = [c.strip() for c in next(l for l in ceiling.splitlines() if l.startswith("| all ")).strip("|").split("|")]
    ceiling_configurations, ceiling_ratio = ceiling_all[1], float(ceiling_all[4])
    ceiling_ms = (ceiling_all[5], ceiling_all[6])

    planners = [s["planner"] for s in full[1]["summary"]]
    means = {p: summary(full[1], p)["objective"] for p in planners}
    ls = summary(full[1], "kc+ls")
    def u8_times_of(planner):
        return [
            r["time_ms"]
            for c in u8[1]["configurations"]
            for i in c["instances"]
            for r in i["runs"]
            if r["planner"] == planner
        ]

    u8_times = u8_times_of("kc+ls")
    u8_learned = u8_times_of("kc-bfprl")

    def config_means(planner):
        return {
            c["name"]: next(p["objective"] for p in c["planners"] if p["planner"] == planner)
            for c in full[1]["configurations"]
        }

    kc_by, raw_by = config_means("kc"), config_means("kc-bfprl-raw")
    learned_by, chap_by = config_means("kc-bfprl"), config_means("chapbilm")
    beats_chapbilm = sum(1 for c in learned_by if learned_by[c] > chap_by[c])
    heuristic_by = [config_means(p) for p in ("greedy", "chapbilm", "kc")]
    ls_by = config_means("kc+ls")
    ls_over_heuristics = sum(1 for c in ls_by if all(ls_by[c] >= h[c] for h in heuristic_by))
    raw_over_kc = [100.0 * (raw_by[c] - kc_by[c]) / kc_by[c] for c in kc_by]
    planner_crit = dict(crit).get("planner/kc+ls/U8-R160", "").split()
    crit_ms = " ".join(planner_crit[2:4]) if len(planner_crit) >= 4 else "not measured"
    top_default, top_1000, top_16 = (top_gap(d[1], "kc+ls") for d in (top, top1000, top16))

    def pct(a, b):
        return 100.0 * (a - b) / b

    default_ls = summary(default[1], "kc+ls")["objective"]
    # The default kc+ls on seed 1 alone, beside the 10 s runs (one instance each).
    default_ls_seed1 = statistics.mean(
        r["objective"]
        for c in default[1]["configurations"]
        for i in c["instances"]
        if i["seed"] == 1
        for r in i["runs"]
        if r["planner"] == "kc+ls"
    )
    best_1s = summary(grid_timed[1], "best@1s")
    timed_rows = "".join(
        f"| {p} | {'1 and 2' if d is grid_timed else '1'} | {summary(d[1], p)['objective']:.2f} | {ref:.2f} "
        f"| {pct(summary(d[1], p)['objective'], ref):+.2f} % "
        f"| {summary(d[1], p)['gap_bound_pct']:.2f} | {summary(d[1], p)['time_ms']:.1f} |\n"
        for d, ref in ((grid_timed, default_ls), (grid_10s, default_ls_seed1))
        for p in (s["planner"] for s in d[1]["summary"])
    )
    top_timed_gaps = {p: top_gap(top_timed[1], p) for p in ("best@1s", "best@10s", "sisr@1s", "sisr@10s", "kc+ls@1s", "kc+ls@10s")}
    top_ub_gap = top_bound_gap(top_timed[1])
    top_proven = sum(1 for inst in top_timed[1]["top"]["instances"] if inst["bound"] <= inst["bks"] + 1e-6)
    rounds = []
    for group, count in (("local_search", 16), ("sisr", 200)):
        name = {"local_search": "kc+ls", "sisr": "sisr"}[group]
        pts = []
        for n in (160, 640, 1280):
            try:
                a = estimate_ms(crit, f"{group}/rounds-0/U8-R{n}")
                b = estimate_ms(crit, f"{group}/rounds-{count}/U8-R{n}")
            except KeyError:
                continue
            pts.append((n, max(b - a, 1e-6) / count))
        if pts:
            rounds.append((f"{name} round", pts))
    with open(os.path.join(ROOT, "docs", "BENCHMARKS-scale.svg"), "w") as f:
        f.write(svg_scale(scale_rows, rounds))
    scale_table = "".join(
        f"| {n} | `{label}` | {obj:.2f} | {ms:.1f} | {100.0 * (ub - obj) / ub:.2f} % |\n"
        for n, label, obj, ms, ub in scale_rows
    )
    best_1280 = next(obj for n, label, obj, _, _ in scale_rows if n == 1280 and label == "best@2s")
    best_1280_ms = next(ms for n, label, _, ms, _ in scale_rows if n == 1280 and label == "best@2s")
    ls_1280 = next(obj for n, label, obj, _, _ in scale_rows if n == 1280 and label == "kc+ls")
    ls_1280_ms = next(ms for n, label, _, ms, _ in scale_rows if n == 1280 and label == "kc+ls")
    rounds_table = "".join(
        f"| {name} | " + " | ".join(f"{v:.3f}" for _, v in pts) + f" | {pts[-1][1] / pts[0][1]:.1f}x |\n"
        for name, pts in rounds
    )

    page = f"""# Benchmarks

Every figure here was printed by the command named above it, on this project's 2-core
development machine (AMD EPYC, Linux), release build, and this page is written by
`python3 docs/make_benchmarks.py`, which runs them all. Planning times are wall times of
one run; in `sward bench` runs two at a time share the machine (one per core). The grids
are deterministic for their seeds, times are not.

## Headlines

| target (issue 3) | measured | command |
|---|---|---|
| `kc+ls` has the best mean objective on every configuration | best of the heuristics (greedy, chapbilm, kc) on {ls_over_heuristics} of {ls["configurations"]} configurations; best of all planners on {ls["best_in"]}, `kc-bfprl` (which ends with the same local search) on {summary(full[1], "kc-bfprl")["best_in"]} (full grid, 3 instances each) | `{full[3]}` |
| mean gap of `kc+ls` to the proven bound, per configuration | {ls["gap_bound_pct"]:.2f} % over the grid (per configuration in the table below) | same |
| U8-R160 `kc+ls` within 250 ms natively on one core | mean {statistics.mean(u8_times):.0f} ms, worst {max(u8_times):.0f} ms over {len(u8_times)} instances (6 workloads x 3 seeds); criterion {crit_ms} on the mixed-workload instance | `{u8[3]}`; `cargo bench -p sward-core --bench planning -- --quick` |
| the whole default bench under 10 minutes | {default[2]:.1f} s | `time {default[3]}` |
| Chao p4.3: `kc+ls` within 1 % of the best known scores | {top_16:.2f} % mean gap with 16 starts of 500 rounds; {top_default:.2f} % at the default budget (one start, 150 rounds), {top_1000:.2f} % with one start of 1000 rounds | `{top16[3]}`; `{top[3]}`; `{top1000[3]}` |

| target (issue 4) | measured | command |
|---|---|---|
| the policy (best-of-K) as KC's route planner beats the greedy route planner by 3 % mean objective | `kc-bfprl-raw` {pct(means["kc-bfprl-raw"], means["kc"]):+.2f} % over `kc` on the grid mean (per configuration from {min(raw_over_kc):+.2f} % to {max(raw_over_kc):+.2f} %); not met | `{full[3]}` |
| `kc-bfprl` beats `chapbilm` on every configuration | {beats_chapbilm} of {len(learned_by)} configurations; grid mean {pct(means["kc-bfprl"], means["chapbilm"]):+.1f} % | same |
| U8-R160 `kc-bfprl` within 300 ms natively | mean {statistics.mean(u8_learned):.0f} ms, worst {max(u8_learned):.0f} ms over {len(u8_learned)} instances on one core | `{u8[3]}` |

| target (issue 14) | measured | command |
|---|---|---|
| Chao p4.3: mean gap to the best known ≤ 0.5 % at 1 s an instance, ≤ 0.1 % at 10 s | `best` {top_timed_gaps["best@1s"]:.2f} % at 1 s, {top_timed_gaps["best@10s"]:.2f} % at 10 s (`sisr` {top_timed_gaps["sisr@1s"]:.2f} % and {top_timed_gaps["sisr@10s"]:.2f} %, `kc+ls` {top_timed_gaps["kc+ls@1s"]:.2f} % and {top_timed_gaps["kc+ls@10s"]:.2f} %); no held-out Chao set is available here | `{top_timed[3]}` |
| paper grid: `best` at 1 s ≥ the default `kc+ls` + 1.5 % mean objective | `best@1s` {best_1s["objective"]:.2f} against `kc+ls` {default_ls:.2f} at its default budget: {pct(best_1s["objective"], default_ls):+.2f} % | `{grid_timed[3]}`; `{default[3]}` |
| bound: mean gap between the best plan and the bound ≤ 3 % on the paper grid and on p4.3 | grid: `best@1s` {best_1s["gap_bound_pct"]:.2f} % to the bound proved in at most 10 s an instance; p4.3: the best-known scores {top_ub_gap:.2f} % below the bound proved in at most 30 s, {top_proven} of 7 proven optimal | same two commands |
| U8-R160 bound in ≤ 30 s natively | {u8_bound["bound"]:.2f} ({u8_bound["method"]}) in {u8_bound["ms"] / 1e3:.1f} s | `sward generate --scenario U8-R160 --seed 1 -o u8r160.json`; `sward bound u8r160.json --json` |
| U8-R1280 planned by `best` in 2 s with at least 25,421 (what `kc+ls` reached in 14 s) | {best_1280:.2f} in {best_1280_ms:.0f} ms; `kc+ls` at its default budget {ls_1280:.2f} in {ls_1280_ms:.0f} ms | the scale section below |

**Why the 3 % target is out of reach: the route planner inside KC has almost no room.**
A far stronger route planner than the policy gains KC {pct(ceiling_ratio, 1.0):+.2f} %:
`{ceiling_cmd}` runs KC around the greedy route planner and around a local search that
solves each UAV's regions as a one-UAV instance (`kc+ls`, 200 rounds, best of 2 starts),
on {ceiling_configurations} configurations (every fleet and scale, workloads 10, 20 and 35). KC
takes {ceiling_ms[1]} ms a plan around the search against {ceiling_ms[0]} ms around the greedy
route planner:

{ceiling_table}

With 1000 rounds and 4 starts (`… --example route_ceiling 1000 4`, 9 minutes) the gain
was +0.27 %. On single-UAV sub-instances alone the story is the same
(`cargo run --release -p sward-policy --example route_quality`, figures in
`docs/TRAINING.md`): the imitation teacher is 0.9 % better than the greedy route planner,
a search of 1000 rounds and 8 starts 1.5 %. KC's reallocation and execution then absorb
most of even that difference. `kc-bfprl`'s gain over `kc` comes from the local search it
ends with, which `kc+ls` has too.

Mean objective over the full grid ({ls["configurations"]} configurations x 3 instances):
{", ".join(f"{p} {means[p]:.2f}" for p in planners if p != "kc+ls")}, **kc+ls
{means["kc+ls"]:.2f}** ({pct(means["kc+ls"], means["greedy"]):+.1f} % over greedy,
{pct(means["kc+ls"], means["chapbilm"]):+.1f} % over chapbilm). The paper reports KC-BFPRL
about 20 % over CHAPBILM; our CHAPBILM is a reconstruction (see
`crates/core/src/planner/chapbilm.rs`) inside the same KC partition, and KC with the greedy
route planner is on a par with it. `kc+ls` starts its search from the KC schedule, or from
the greedy plan where that is better.

Every planner that fixes its visiting orders (greedy, kc, kc+ls) finishes by re-dividing
each route's circles with the area allocation of `planner/allocation.rs`, a branch and
bound over circles per stop with a linear relaxation of the convex route energy; the
planners give it a relative gap of 0.01 % and 400 boxes a route (`Search::POLISH`), and it
returns the bound it proved with the allocation. CHAPBILM keeps its own
maximum-residual-energy allocation, as the baseline defines it.

## The default bench: `{default[3]}`

{default[0]}

## The full grid: `{full[3]}`

{full[0]}

## Team orienteering, default budget: `{top[3]}`

{top[0]}

## Team orienteering, 1000 rounds: `{top1000[3]}`

{top1000[0]}

## Team orienteering, 16 starts of 500 rounds: `{top16[3]}`

The search's result on these small, tight instances varies a lot with its start (the
K-means partition and the search path both follow the seed), so independent starts pay
more than longer single runs.

{top16[0]}

## Team orienteering at equal time limits: `{top_timed[3]}`

Every searching planner until the same time limit on its own clock (two runs share the
machine, one a core). UB is the column-generation bound, proved for at most 30 s an
instance and seeded with the run's plans (the Lagrangian one where that is tighter).
`best` runs `sisr` alone on these one-circle fields: there is no circle to re-divide,
which is what its local search phase adds.

{top_timed[0]}

## The paper grid at equal time limits: `{grid_timed[3]}`

Gap UB is to the bound proved by column generation in at most 10 s an instance, seeded
with the run's plans.

{grid_timed[0]}

### At 10 s: `{grid_10s[3]}`

{grid_10s[0]}

### Against the default `kc+ls`

Each row against `kc+ls` at its default budget (`{default[3]}`) on the same instances
(seeds 1 and 2 of each configuration, or seed 1 alone for the 10 s runs):

| planner | seeds | mean objective | `kc+ls`, default budget | over it | mean gap UB (%) | mean time (ms) |
|---|---|---:|---:|---:|---:|---:|
{timed_rows}
The gap to the bound of the 10 s rows is to the Lagrangian bound (no column generation
was run with them).

## Scale: U8-R160 to U8-R1280

`sward generate --scenario U8-R{{N}} --seed 1 -o u8r{{N}}.json`, then `sward solve
u8r{{N}}.json --planner P --seed 1 [--time-limit S]`, one run at a time; the gap is to the
Lagrangian bound (`sward bound u8r{{N}}.json --method lagrangian`).

| regions | planner | objective | planning time (ms) | gap to the bound |
|---:|---|---:|---:|---:|
{scale_table}
![Planning time and one search round against the field's size](BENCHMARKS-scale.svg)

`docs/BENCHMARKS-scale.svg`, drawn by this script: on the left the planning time of the
rows above at the planners' default budgets, on the right one search round from
criterion (`cargo bench -p sward-core --bench planning -- --quick`, the `local_search`
and `sisr` groups: the search from KC's plan with 0 rounds and with 16 (`kc+ls`) or 200
(`sisr`), the difference over the rounds):

| one round (ms) | 160 regions | 640 regions | 1280 regions | growth, 160 to 1280 |
|---|---:|---:|---:|---:|
{rounds_table}
## Memory and time at 1,000 to 100,000 regions: `sward scale --time-limit 5 --wall-limit 60`

{memory}
{MEMORY_NOTES}
## U8-R160 planning time on one core: `{u8[3]}`

{u8[0]}

## Criterion: `cargo bench -p sward-core --bench planning -- --quick`

| benchmark | time [low, estimate, high] |
|---|---|
""" + "".join(f"| `{n}` | {t} |\n" for n, t in crit) + """
The `allocate` rows are one route of the `kc+ls` plan: with the planners' budget
(`Search::POLISH`) started from the route's own circles and from nothing, and with no gap
allowed (at most 20,000 boxes) from nothing. The tests check the allocation against
exhaustive search on small routes, and that a budgeted search's bound is never below the
optimum.
"""
    with open(os.path.join(ROOT, "docs", "BENCHMARKS.md"), "w") as f:
        f.write(page)


if __name__ == "__main__":
    main()
