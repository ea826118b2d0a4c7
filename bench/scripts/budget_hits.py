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
which). LOG=1 in the environment prints every render (ms, preset, tolerance).
usage: budget_hits.py VOXEL_BINARY[,VOXEL_BINARY] COLOR.png HEIGHT.png [ROUNDS] [WARM] [SEED] [N:PRESET ...]"""
import http.client, json, os, random, re, statistics, subprocess, sys, tempfile, time

binaries = sys.argv[1].split(",")
color, height = sys.argv[2:4]
rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 100
warm = int(sys.argv[5]) if len(sys.argv) > 5 else 10
seed = int(sys.argv[6]) if len(sys.argv) > 6 else 28
budgets = [(float(a.split(":")[0]), a.split(":")[1]) for a in sys.argv[7:]] or \
    [(2.0, "any"), (5.0, "any"), (20.0, "any")]
log = os.environ.get("LOG") == "1"


def start(binary):
    work = tempfile.mkdtemp(prefix="voxel-budget-")
    config = os.path.join(work, "serve.json")
    with open(config, "w") as f:
        json.dump({"bind": "127.0.0.1", "port": 0, "datasets": "", "log_level": "warn",
                   "maps": [{"name": "comanche", "color": color, "height": height}]}, f)
    out = open(os.path.join(work, "serve.out"), "w+")
    server = subprocess.Popen([binary, "serve", "--config", config], stdout=out, stderr=subprocess.STDOUT)
    for _ in range(400):
        out.seek(0)
        m = re.search(r"http://127\.0\.0\.1:(\d+)", out.read())
        if m:
            return server, http.client.HTTPConnection("127.0.0.1", int(m.group(1)), timeout=60)
        time.sleep(0.05)
    server.terminate()
    sys.exit(f"voxel serve ({binary}) did not start")


def load():
    return " ".join(open("/proc/loadavg").read().split()[:3])


servers = []
try:
    for b in binaries:
        servers.append(start(b))
    print(f"== machine: {os.cpu_count()} cores, load {load()}")
    rnd = random.Random(seed)
    rows = []
    for budget, preset in budgets:
        stats = [{"hits": 0, "ms": [], "tols": [], "presets": {}} for _ in binaries]
        for i in range(warm + rounds):
            path = (f"/v1/render?dataset=comanche&x={rnd.uniform(0, 1024):.1f}&y={rnd.uniform(0, 1024):.1f}"
                    f"&alt={rnd.uniform(30, 250):.0f}&alt_ref=agl&heading={rnd.uniform(0, 360):.1f}"
                    f"&pitch={rnd.uniform(-30, 5):.1f}&width=1280&height=720&distance=1000"
                    + ("" if preset == "any" else f"&quality={preset}") + f"&budget_ms={budget:g}&format=jpeg")
            order = list(range(len(binaries)))
            if i % 2:
                order.reverse()
            line = []
            for k in order:
                conn = servers[k][1]
                conn.request("GET", path)
                r = conn.getresponse()
                r.read()
                if r.status != 200:
                    print(f"  {r.status} from {binaries[k]} for {path}")
                    continue
                ms = float(r.getheader("X-Voxel-Render-Ms"))
                tol, chosen = r.getheader("X-Voxel-Tolerance"), r.getheader("X-Voxel-Quality")
                line.append(f"[{k}] {ms:6.2f} ms {chosen} {tol} px")
                if i < warm:
                    continue
                s = stats[k]
                s["ms"].append(ms)
                s["tols"].append(float(tol))
                s["presets"][chosen] = s["presets"].get(chosen, 0) + 1
                s["hits"] += abs(ms - budget) <= 0.25 * budget
            if log:
                print(f"  {budget:g} ms {'warm' if i < warm else 'view'} {i:3d}: " + "; ".join(sorted(line)))
        for k, s in enumerate(stats):
            n = len(s["ms"])
            q = statistics.quantiles(s["ms"], n=20) if n > 1 else [0] * 19
            rows.append((budget, preset, binaries[k], s["hits"], n, q[0], statistics.median(s["ms"] or [0]), q[18],
                         ", ".join(f"{p} {c}" for p, c in sorted(s["presets"].items())),
                         statistics.median(s["tols"] or [0])))
    print(f"== load after: {load()}")
    print("| budget | preset asked | binary | renders in N +- 25 % | render ms p5 / p50 / p95 | presets chosen | "
          "tolerance (median) |")
    print("|---|---|---|---|---|---|---|")
    for budget, preset, b, hits, n, p5, p50, p95, presets, tol in rows:
        share = f"{hits} / {n} = {100 * hits / n:.0f} %" if n else "0 / 0"
        print(f"| {budget:g} ms | {preset} | {b} | {share} | {p5:.2f} / {p50:.2f} / {p95:.2f} | {presets} | {tol:g} px |")
finally:
    for server, _ in servers:
        server.terminate()
        server.wait()
