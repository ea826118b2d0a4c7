"""`voxel serve` with one Comanche map pair, for the budget scripts (budget_hits.py, budget_floor.py):
start(binary, color, height) -> (process, HTTPConnection); get(conn, path) -> (status, headers dict);
load() -> the load average (1, 5, 15 min)."""
import http.client, json, os, re, subprocess, sys, tempfile, time


def start(binary, color, height):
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


def get(conn, path):
    conn.request("GET", path)
    r = conn.getresponse()
    r.read()
    return r.status, {k.lower(): v for k, v in r.getheaders()}


def load():
    return " ".join(open("/proc/loadavg").read().split()[:3])


def random_view(rnd):
    """A 1280x720 view of the map from the seeded generator: position, heading, pitch, height above ground."""
    return (f"/v1/render?dataset=comanche&x={rnd.uniform(0, 1024):.1f}&y={rnd.uniform(0, 1024):.1f}"
            f"&alt={rnd.uniform(30, 250):.0f}&alt_ref=agl&heading={rnd.uniform(0, 360):.1f}"
            f"&pitch={rnd.uniform(-30, 5):.1f}&width=1280&height=720&distance=1000&format=jpeg")
