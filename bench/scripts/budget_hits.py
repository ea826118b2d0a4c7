#!/usr/bin/env python3
"""The time budget's hit rate (issue 28): starts `voxel serve` with one Comanche map pair, then for
each budget N (default 2, 5, 20 ms) asks for ROUNDS 1280x720 views, a new random camera each
(position, heading, pitch, altitude above the ground), with budget_ms=N and the preset of that
budget, and reports the share of renders whose X-Voxel-Render-Ms is within N +- 25 %, after the
first WARM renders of each budget (the cost model of a fresh server knows nothing yet: they fit it,
and are listed apart). Cameras come from a seed: equal runs ask for equal views. PRESET `any` (the
default) names no quality: the budget picks the preset too (X-Voxel-Quality says which).
usage: budget_hits.py VOXEL_BINARY COLOR.png HEIGHT.png [ROUNDS] [WARM] [SEED] [N:PRESET ...]"""
import http.client, json, os, random, re, statistics, subprocess, sys, tempfile, time

binary, color, height = sys.argv[1:4]
rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 100
warm = int(sys.argv[5]) if len(sys.argv) > 5 else 10
seed = int(sys.argv[6]) if len(sys.argv) > 6 else 28
budgets = [(float(a.split(":")[0]), a.split(":")[1]) for a in sys.argv[7:]] or \
    [(2.0, "any"), (5.0, "any"), (20.0, "any")]

work = tempfile.mkdtemp(prefix="voxel-budget-")
config = os.path.join(work, "serve.json")
with open(config, "w") as f:
    json.dump({"bind": "127.0.0.1", "port": 0, "datasets": "", "log_level": "warn",
               "maps": [{"name": "comanche", "color": color, "height": height}]}, f)
out = open(os.path.join(work, "serve.out"), "w+")
server = subprocess.Popen([binary, "serve", "--config", config], stdout=out, stderr=subprocess.STDOUT)
try:
    port = None
    for _ in range(400):
        out.seek(0)
        m = re.search(r"http://127\.0\.0\.1:(\d+)", out.read())
        if m:
            port = int(m.group(1))
            break
        time.sleep(0.05)
    if port is None:
        sys.exit("voxel serve did not start")
    print(f"== machine: {os.cpu_count()} cores, load {' '.join(open('/proc/loadavg').read().split()[:3])}")
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    rnd = random.Random(seed)
    summary = []
    for budget, preset in budgets:
        hits, counted, ms_all, tols, presets = 0, 0, [], [], {}
        for i in range(warm + rounds):
            path = (f"/v1/render?dataset=comanche&x={rnd.uniform(0, 1024):.1f}&y={rnd.uniform(0, 1024):.1f}"
                    f"&alt={rnd.uniform(30, 250):.0f}&alt_ref=agl&heading={rnd.uniform(0, 360):.1f}"
                    f"&pitch={rnd.uniform(-30, 5):.1f}&width=1280&height=720&distance=1000"
                    + ("" if preset == "any" else f"&quality={preset}") + f"&budget_ms={budget:g}&format=jpeg")
            conn.request("GET", path)
            r = conn.getresponse()
            r.read()
            if r.status != 200:
                print(f"  {r.status} for {path}")
                continue
            ms = float(r.getheader("X-Voxel-Render-Ms"))
            if i < warm:
                continue
            counted += 1
            ms_all.append(ms)
            tols.append(float(r.getheader("X-Voxel-Tolerance")))
            chosen = r.getheader("X-Voxel-Quality")
            presets[chosen] = presets.get(chosen, 0) + 1
            hits += abs(ms - budget) <= 0.25 * budget
        share = hits / counted if counted else 0
        q = statistics.quantiles(ms_all, n=20) if len(ms_all) > 1 else [0] * 19
        print(f"budget {budget:g} ms ({preset}): {hits}/{counted} in [{0.75 * budget:g}, {1.25 * budget:g}] ms "
              f"= {100 * share:.0f} %; render ms p5 {q[0]:.2f} p50 {statistics.median(ms_all):.2f} p95 {q[18]:.2f}; "
              f"tolerance {min(tols):g}..{max(tols):g} px (median {statistics.median(tols):g}); presets "
              + ", ".join(f"{k} {v}" for k, v in sorted(presets.items())))
        summary.append(share)
    print(f"== load after: {' '.join(open('/proc/loadavg').read().split()[:3])}")
finally:
    server.terminate()
    server.wait()
