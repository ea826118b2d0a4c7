#!/usr/bin/env python3
"""Mixed load for bench_server.sh: CONNECTIONS keep-alive clients; of each client's requests a share
SHARE (every round(1 / SHARE)-th, staggered between clients) is `reference` 640x360, the others
`fast` 1280x720, a random camera each; prints latency percentiles per
kind and the status counts. usage: mixed_load.py PORT DATASET SIDE SECONDS CONNECTIONS SHARE"""
import http.client, random, sys, threading, time

port, name, side, seconds, conns, share = (int(sys.argv[1]), sys.argv[2], int(sys.argv[3]),
                                           float(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]))
results = {"fast": [], "reference": []}
status = {}
lock = threading.Lock()

def client(seed):
    rnd = random.Random(seed)
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    end = time.monotonic() + seconds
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
        except Exception:
            code = "error"
            conn.close()
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        ms = (time.monotonic() - t0) * 1000
        with lock:
            status[(kind, code)] = status.get((kind, code), 0) + 1
            if code == 200:
                results[kind].append(ms)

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
