#!/usr/bin/env python3
"""Mixed load for bench_server.sh: CONNECTIONS keep-alive clients; of each client's requests a share
SHARE (every round(1 / SHARE)-th, staggered between clients) is `reference` 640x360, the others
`fast` 1280x720, a random camera each; prints latency percentiles per
kind, the status counts, and the five slowest `fast` requests with when they were sent and the
server's own split of their time (X-Voxel-Queue-Ms, -Render-Ms, -Encode-Ms), so that a p99 can
be told apart into waiting, rendering (cold tiles) and encoding. The first WARM seconds (default
0) run the same mix with their latencies uncounted (any failure among them is still listed, as
`warm-up`): a freshly started server decodes its tiles then (the issue's p99 is
about fast requests waiting behind slow ones, which a cold start would hide).
usage: mixed_load.py PORT DATASET SIDE SECONDS CONNECTIONS SHARE [WARM]"""
import http.client, random, sys, threading, time

port, name, side, seconds, conns, share = (int(sys.argv[1]), sys.argv[2], int(sys.argv[3]),
                                           float(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]))
warm = float(sys.argv[7]) if len(sys.argv) > 7 else 0.0
results = {"fast": [], "reference": []}
slowest = []  # (ms, seconds since start, queue, render, encode) of fast requests
start = time.monotonic()
status = {}
lock = threading.Lock()

def client(seed):
    rnd = random.Random(seed)
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    end = start + warm + seconds
    every, count = max(1, round(1 / share)) if share > 0 else 0, seed
    while time.monotonic() < end:
        count += 1
        slow = every > 0 and count % every == 0
        kind = "reference" if slow else "fast"
        w, h = (640, 360) if slow else (1280, 720)
        path = (f"/v1/render?dataset={name}&x={rnd.randint(200, side - 200)}&y={rnd.randint(200, side - 200)}"
                f"&alt={rnd.randint(40, 200)}&alt_ref=agl&heading={rnd.randint(0, 359)}&pitch=-8"
                f"&width={w}&height={h}&distance=1500&quality={kind}&format=png")
        t0 = time.monotonic()
        try:
            conn.request("GET", path)
            r = conn.getresponse()
            r.read()
            code = r.status
            split = tuple(r.getheader(f"X-Voxel-{h}-Ms", "?") for h in ("Queue", "Render", "Encode"))
        except Exception:
            code = "error"
            conn.close()
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        ms = (time.monotonic() - t0) * 1000
        if t0 - start < warm:  # warm-up: latencies not counted, failures still shown
            if code != 200:
                with lock:
                    status[("warm-up " + kind, code)] = status.get(("warm-up " + kind, code), 0) + 1
            continue
        with lock:
            status[(kind, code)] = status.get((kind, code), 0) + 1
            if code == 200:
                results[kind].append(ms)
                if kind == "fast":
                    slowest.append((ms, t0 - start - warm) + split)

threads = [threading.Thread(target=client, args=(i,)) for i in range(conns)]
for t in threads: t.start()
for t in threads: t.join()

def pct(v, p):
    v = sorted(v)
    return v[min(len(v) - 1, int(p / 100 * len(v)))] if v else float("nan")

f = results["fast"]
counts = ", ".join(f"{k} {c}: {n}" for (k, c), n in sorted(status.items(), key=str))
print(f"fast p50 {pct(f, 50):.1f} ms p99 {pct(f, 99):.1f} ms ({len(f)} ok); reference p50 "
      f"{pct(results['reference'], 50):.0f} ms; statuses {counts}")
print("  slowest fast: " + "; ".join(f"{ms:.0f} ms at {t:.1f} s (queue {q}, render {r}, encode {e})"
                                     for ms, t, q, r, e in sorted(slowest, reverse=True)[:5]))
