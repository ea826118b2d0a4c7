#!/usr/bin/env python3
"""The floor of the time budget's hit rate (issue 28): how much of the miss is the machine. Starts
`voxel serve` with one Comanche pair and renders each of CAMERAS random 1280x720 views (seeded as
budget_hits.py's) REPEAT times in a row at each fixed setting (preset and tolerance, no budget), after
3 uncounted, and reports per setting the share of renders within +- 25 % of that view's median
X-Voxel-Render-Ms: the best any budget can do on this machine for a view whose time it knew exactly.
usage: budget_floor.py VOXEL_BINARY COLOR.png HEIGHT.png [CAMERAS] [REPEAT] [SEED] [PRESET:TOLERANCE ...]"""
import random, statistics, sys

from comanche_server import get, load, random_view, start

binary, color, height = sys.argv[1:4]
cameras = int(sys.argv[4]) if len(sys.argv) > 4 else 5
repeat = int(sys.argv[5]) if len(sys.argv) > 5 else 50
seed = int(sys.argv[6]) if len(sys.argv) > 6 else 28
settings = [(a.split(":")[0], a.split(":")[1]) for a in sys.argv[7:]] or \
    [("balanced", "8"), ("high", "128"), ("high", "0.0625")]

server, conn = start(binary, color, height)
try:
    print(f"== machine load {load()}")
    rnd = random.Random(seed)
    views = [random_view(rnd) for _ in range(cameras)]
    print("| setting | view | median ms | within +- 25 % of the median | ms p5 / p95 |")
    print("|---|---|---|---|---|")
    totals = {}
    for preset, tol in settings:
        for v, path in enumerate(views):
            query = path + f"&quality={preset}&tolerance={tol}"
            ms = []
            for i in range(3 + repeat):
                status, h = get(conn, query)
                if status != 200:
                    sys.exit(f"{status} for {query}")
                if i >= 3:
                    ms.append(float(h["x-voxel-render-ms"]))
            med = statistics.median(ms)
            inside = sum(abs(m - med) <= 0.25 * med for m in ms)
            q = statistics.quantiles(ms, n=20)
            t = totals.setdefault((preset, tol), [0, 0, []])
            t[0] += inside
            t[1] += len(ms)
            t[2].append(med)
            print(f"| {preset} {tol} px | {v} | {med:.2f} | {inside} / {len(ms)} | {q[0]:.2f} / {q[18]:.2f} |")
    print(f"== load after {load()}")
    print("| setting | views' medians, ms | renders within +- 25 % of their view's median |")
    print("|---|---|---|")
    for (preset, tol), (inside, n, meds) in totals.items():
        print(f"| {preset} {tol} px | {min(meds):.2f} - {max(meds):.2f} | {inside} / {n} = {100 * inside / n:.0f} % |")
finally:
    server.terminate()
    server.wait()
