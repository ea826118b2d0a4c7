#!/usr/bin/env python3
"""The time budget's hit rate (issue 28): starts `voxel serve` with one Comanche map pair (one server
per binary given, VOXEL_BINARY as A or A,B), then for each budget N (default 2, 5, 20 ms) asks for
ROUNDS 1280x720 views, a new random camera each (position, heading, pitch, altitude above the
ground), with budget_ms=N and the preset of that budget, and reports the share of renders whose
X-Voxel-Render-Ms is within N +- 25 %, after the first WARM renders of each budget (the cost model of
a fresh server knows nothing yet: they fit it, and are not counted). With two binaries each camera
goes to both servers in turn (alternating which first), so both see the same views under the same
load: the comparison is a ratio of one run. Cameras come from a seed: equal runs ask for equal views.
PRESET `any` (the default) names no quality: the budget picks the preset too (X-Voxel-Quality says
which). LOG=1 in the environment prints every render (ms, predicted ms, preset, tolerance).
Each counted miss is classified: `aim` when the model's own prediction (X-Voxel-Predicted-Ms) was
outside the band (the rung's range or the model's state put it there), else the same view is
rendered again at the preset and tolerance used, without a budget: `machine` when that render is
inside the band (the first was preempted or slowed), `view` when it misses too (the view's time is
not the model's). A server that sends no prediction has its misses counted as `unclassified`.
usage: budget_hits.py VOXEL_BINARY[,VOXEL_BINARY] COLOR.png HEIGHT.png [ROUNDS] [WARM] [SEED] [N:PRESET ...]"""
import os, random, statistics, sys

from comanche_server import get, load, random_view, start

binaries = sys.argv[1].split(",")
color, height = sys.argv[2:4]
rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 100
warm = int(sys.argv[5]) if len(sys.argv) > 5 else 10
seed = int(sys.argv[6]) if len(sys.argv) > 6 else 28
budgets = [(float(a.split(":")[0]), a.split(":")[1]) for a in sys.argv[7:]] or \
    [(2.0, "any"), (5.0, "any"), (20.0, "any")]
log = os.environ.get("LOG") == "1"


def inside(ms, budget):
    return abs(ms - budget) <= 0.25 * budget


servers = []
try:
    for b in binaries:
        servers.append(start(b, color, height))
    print(f"== machine: {os.cpu_count()} cores, load {load()}")
    rnd = random.Random(seed)
    rows = []
    for budget, preset in budgets:
        stats = [{"hits": 0, "ms": [], "tols": [], "presets": {}, "why": {}} for _ in binaries]
        for i in range(warm + rounds):
            view = random_view(rnd)
            path = view + ("" if preset == "any" else f"&quality={preset}") + f"&budget_ms={budget:g}"
            order = list(range(len(binaries)))
            if i % 2:
                order.reverse()
            line = []
            for k in order:
                conn = servers[k][1]
                status, h = get(conn, path)
                if status != 200:
                    print(f"  {status} from {binaries[k]} for {path}")
                    continue
                ms = float(h["x-voxel-render-ms"])
                tol, chosen = h["x-voxel-tolerance"], h["x-voxel-quality"]
                predicted = float(h["x-voxel-predicted-ms"]) if "x-voxel-predicted-ms" in h else None
                line.append(f"[{k}] {ms:6.2f} ms (predicted {predicted}) {chosen} {tol} px")
                if i < warm:
                    continue
                s = stats[k]
                s["ms"].append(ms)
                s["tols"].append(float(tol))
                s["presets"][chosen] = s["presets"].get(chosen, 0) + 1
                if inside(ms, budget):
                    s["hits"] += 1
                    continue
                if predicted is None:
                    why = "unclassified"
                elif not inside(predicted, budget):
                    why = "aim"
                else:
                    again = float(get(conn, f"{view}&quality={chosen}&tolerance={tol}")[1]["x-voxel-render-ms"])
                    why = "machine" if inside(again, budget) else "view"
                s["why"][why] = s["why"].get(why, 0) + 1
            if log:
                print(f"  {budget:g} ms {'warm' if i < warm else 'view'} {i:3d}: " + "; ".join(sorted(line)))
        for k, s in enumerate(stats):
            n = len(s["ms"])
            q = statistics.quantiles(s["ms"], n=20) if n > 1 else [0] * 19
            rows.append((budget, preset, binaries[k], s["hits"], n, q[0], statistics.median(s["ms"] or [0]), q[18],
                         ", ".join(f"{p} {c}" for p, c in sorted(s["presets"].items())),
                         statistics.median(s["tols"] or [0]),
                         ", ".join(f"{w} {c}" for w, c in sorted(s["why"].items()))))
    print(f"== load after: {load()}")
    print("| budget | preset asked | binary | renders in N +- 25 % | render ms p5 / p50 / p95 | presets chosen | "
          "tolerance (median) | misses |")
    print("|---|---|---|---|---|---|---|---|")
    for budget, preset, b, hits, n, p5, p50, p95, presets, tol, why in rows:
        share = f"{hits} / {n} = {100 * hits / n:.0f} %" if n else "0 / 0"
        print(f"| {budget:g} ms | {preset} | {b} | {share} | {p5:.2f} / {p50:.2f} / {p95:.2f} | {presets} | {tol:g} px "
              f"| {why} |")
finally:
    for server, _ in servers:
        server.terminate()
        server.wait()
