#!/usr/bin/env python3
"""The attacks of issue 11, black-box, against any build of `voxel serve` (not a ctest test: the
regression tests are tests/server/hardening_test.cpp; this script shows what an old build did).

usage: scripts/attack.py VOXEL_BINARY [SHARED_DATA_DIR]
       scripts/attack.py --against PORT --pid PID --seconds S --log FILE [--dataset NAME]
         (the hostile share of scripts/soak.sh against a server running on 127.0.0.1:PORT:
         smuggling, slow bodies, Range floods, idle connections in loops, a line per round)

Starts VOXEL_BINARY serve on 127.0.0.1 (a port of its choosing) with a config of keys every build
knows, on data/rmnp_dem.tif ingested by that same binary and, when the shared data folder has them,
the Comanche map pair C1W/D1 (periodic, for the flyover attacks). Runs each attack for a few seconds
and prints `held` or `BROKE` with what was measured; exits 1 when any broke. Every connection goes to
127.0.0.1 only, every attack is bounded in time, and the server is killed at the end.
"""
import json, os, shutil, signal, socket, subprocess, sys, tempfile, threading, time, urllib.request

root = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
results = []
# `--against PORT --pid PID --seconds S --log FILE [--dataset NAME]`: no server of its own; the
# hostile share of scripts/soak.sh (hostile_loop below) against a server already running.
against = "--against" in sys.argv
if against:
    opts = dict(zip(sys.argv[1::2], sys.argv[2::2]))
    port, server_pid = int(opts["--against"]), int(opts["--pid"])
    hostile_log = open(opts["--log"], "a", buffering=1)
    hostile_dataset = opts.get("--dataset", "rmnp")
    report_lock = threading.Lock()
    maps = []
else:
    binary = os.path.abspath(sys.argv[1])
    shared = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "../../shared/data")
    work = tempfile.mkdtemp(prefix="voxel_attack.")
    datasets = os.path.join(work, "datasets")
    os.makedirs(datasets)


def report(name, held, what):
    results.append(held)
    if against:
        with report_lock:
            hostile_log.write(f"{int(time.time())} {'held' if held else 'BROKE'} {name}: {what}\n")
        return
    print(f"  {'held ' if held else 'BROKE'}  {name}: {what}", flush=True)


def ingest(name, dem, *extra):
    subprocess.run([binary, "ingest", dem, *extra, "--out", os.path.join(datasets, name)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def start_server():
    """Ingests the datasets, starts `binary serve`; returns (the process, its port)."""
    global maps
    ingest("rmnp", os.path.join(root, "data/rmnp_dem.tif"), "--imagery", os.path.join(root, "data/rmnp_rgb.tif"))
    shutil.copytree(os.path.join(datasets, "rmnp"), os.path.join(datasets, "broken"))
    shutil.copytree(os.path.join(datasets, "rmnp"), os.path.join(datasets, "periodic"))  # wraps around: paths unbounded
    with open(os.path.join(datasets, "periodic/manifest.json")) as f:
        manifest = json.load(f)
    manifest["periodic"] = True
    with open(os.path.join(datasets, "periodic/manifest.json"), "w") as f:
        json.dump(manifest, f)
    shutil.copytree(os.path.join(datasets, "rmnp"), os.path.join(datasets, "bigtile"))  # gets an oversized tile
    color, height = os.path.join(shared, "comanche/C1W.png"), os.path.join(shared, "comanche/D1.png")
    maps = [{"name": "c1w", "color": color, "height": height}] if os.path.exists(color) else []
    config = {"bind": "127.0.0.1", "port": 0, "datasets": datasets, "log_level": "error", "maps": maps}
    with open(os.path.join(work, "serve.json"), "w") as f:
        json.dump(config, f)
    serve_out = open(os.path.join(work, "serve.out"), "w+")
    process = subprocess.Popen([binary, "serve", "--config", os.path.join(work, "serve.json")], stdout=serve_out,
                               stderr=subprocess.STDOUT)
    text = ""
    for _ in range(200):
        serve_out.seek(0)
        text = serve_out.read()
        if "http://127.0.0.1:" in text:
            return process, int(text.split("http://127.0.0.1:")[1].split("/")[0].split()[0])
        time.sleep(0.05)
    print("the server did not start:", text)
    sys.exit(2)


if not against:
    server, port = start_server()
    server_pid = server.pid
    print(f"== {binary}: serving on 127.0.0.1:{port}")


def get(path, timeout=5.0, headers=None):
    """(status, body, seconds); status None when no answer came within the timeout."""
    req = urllib.request.Request(f"http://127.0.0.1:{port}{path}", headers=headers or {})
    t0 = time.monotonic()
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.read(), time.monotonic() - t0
    except urllib.error.HTTPError as e:
        return e.code, e.read(), time.monotonic() - t0
    except Exception:
        return None, b"", time.monotonic() - t0


def rss_mib():
    with open(f"/proc/{server_pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0


def cpu_s():
    with open(f"/proc/{server_pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def connect():
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    return s


def read_until_closed_or(s, seconds, want=None):
    """Bytes read until the peer closes, `want` appears, or `seconds` pass."""
    s.settimeout(0.2)
    data, end = b"", time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            chunk = s.recv(65536)
        except socket.timeout:
            continue
        except OSError:
            break
        if not chunk:
            break
        data += chunk
        if want and data.count(want[0]) >= want[1]:
            break
    return data


VIEW = "/v1/render?dataset=rmnp&x=400&y=400&alt=600&pitch=-20&width=160&height=90&quality=fast"
if against and hostile_dataset != "rmnp":
    VIEW = f"/v1/render?dataset={hostile_dataset}&x=150&y=190&alt=150&pitch=-20&width=160&height=90&quality=fast"
FLYOVER = ('{"frame_count": 2, "clearance": true, '
           '"render": {"width": 32, "height": 24, "quality": "fast", "distance": 300}, '
           '"keyframes": [{"t": 0, "x": 10, "y": 10, "alt": 300, "pitch": -10}, '
           '{"t": 1, "x": 1e8, "y": 7e7, "alt": 300, "pitch": -10}]}')


def health_worst(seconds):
    worst, end = 0.0, time.monotonic() + seconds
    while time.monotonic() < end:
        status, _, t = get("/healthz", timeout=2)
        worst = max(worst, t if status == 200 else 99)
        time.sleep(0.1)
    return worst


def slowloris():
    stop = threading.Event()

    def drip():
        try:
            s = connect()
            for ch in "GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: " + "a" * 400:
                if stop.is_set():
                    break
                s.send(ch.encode())
                time.sleep(0.05)
            s.close()
        except OSError:
            pass

    threads = [threading.Thread(target=drip) for _ in range(50)]
    for t in threads:
        t.start()
    time.sleep(1)
    worst = health_worst(4)
    stop.set()
    for t in threads:
        t.join()
    report("slowloris (50 connections, a header byte each 50 ms)", worst < 1, f"worst /healthz {worst:.2f} s")


def header_flood():
    before = rss_mib()
    codes = []

    def flood():
        try:
            s = connect()
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
            line = b"X-Flood: " + b"a" * 8000 + b"\r\n"
            for _ in range(1600):  # ~13 MB of headers
                s.sendall(line)
            s.sendall(b"\r\n")
            codes.append(read_until_closed_or(s, 3)[:12])
            s.close()
        except OSError:
            codes.append(b"reset")

    threads = [threading.Thread(target=flood) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=30)
    grown = rss_mib() - before
    report("header flood (8 requests of ~13 MB of headers)", grown < 100, f"RSS grew {grown:.0f} MiB")


def one_lock():
    if not maps:
        return report("fast view during a reference render", False, "skipped: no Comanche map pair")
    slow = threading.Thread(target=get, args=(
        "/v1/render?dataset=c1w&x=512&y=800&alt=150&width=1280&height=720&quality=reference", 30))
    slow.start()
    time.sleep(1)
    status, _, t = get(VIEW, timeout=10)
    slow.join()
    report("fast view 1 s into a reference render", status == 200 and t < 0.5, f"status {status} in {t:.2f} s")


def pipelining():
    s = connect()
    s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n" * 3)
    data = read_until_closed_or(s, 3, (b"HTTP/1.1 ", 3))
    s.close()
    n = data.count(b"HTTP/1.1 ")
    report("three pipelined requests in one write", n == 3, f"{n} responses")


def huge_length(length, label):
    s = connect()
    t0 = time.monotonic()
    s.sendall(f"POST /v1/flyover?dataset=rmnp HTTP/1.1\r\nHost: x\r\nContent-Length: {length}\r\n\r\n".encode())
    data = b""
    for _ in range(20):  # trickle a byte every 100 ms for at most 2 s
        try:
            s.send(b"{")
        except OSError:
            break
        data += read_until_closed_or(s, 0.1)
        if data:
            break
    t = time.monotonic() - t0
    s.close()
    code = data[9:12].decode(errors="replace") if data else "none"
    report(f"Content-Length {label}, body trickled", code == "413" and t < 1.5, f"status {code} after {t:.2f} s")


def bad_utf8_name():
    status, body, _ = get("/v1/render?dataset=%c0%ae&x=1&y=1&alt=100")
    report("non-UTF-8 dataset name", status == 400, f"status {status}")


def tiny_fov():
    status, body, _ = get(VIEW + "&fov=1e-320")
    report("fov=1e-320", status == 400, f"status {status}")


def idle_keepalive():
    idle = []
    for _ in range(20):
        s = connect()
        s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
        read_until_closed_or(s, 0.5, (b"HTTP/1.1 ", 1))
        idle.append(s)
    status, _, t = get(VIEW, timeout=10)
    for s in idle:
        s.close()
    report("a request behind 20 idle keep-alive connections", status == 200 and t < 1, f"{status} in {t:.2f} s")


def close_after_error():
    # A malformed request (an unknown method) with Connection: close, on each of the server's
    # workers at once: a worker held after the error reply keeps the next request waiting.
    socks = [connect() for _ in range(20)]
    for s in socks:
        s.sendall(b"BREW /pot HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
    time.sleep(0.2)
    status, _, t = get("/healthz", timeout=10)
    for s in socks:
        s.close()
    report("20 malformed requests with Connection: close, then /healthz", status == 200 and t < 1,
           f"/healthz {status} after {t:.2f} s")


def nul_in_value():
    status, body, _ = get("/v1/render?dataset=rmnp%00secret&x=1&y=1&alt=100")
    text = body.decode(errors="replace")
    report("%00 in a value", "secret" in text, f"status {status}, message {'keeps' if 'secret' in text else 'cuts'} "
           "what follows the NUL")


def flyover_outlives_client():
    body = FLYOVER.encode()
    s = connect()
    s.sendall(b"POST /v1/flyover?dataset=periodic HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
              b"Content-Length: " + str(len(body)).encode() + b"\r\n\r\n" + body)
    time.sleep(1.5)
    s.close()
    time.sleep(1)
    c0 = cpu_s()
    time.sleep(2)
    used = cpu_s() - c0
    report("flyover (path 1e8 cells) after its client left", used < 0.5, f"{used:.2f} s CPU in the 2 s after")


def broken_tiles():
    level0 = os.path.join(datasets, "broken/L0/height")
    for name in os.listdir(level0):
        with open(os.path.join(level0, name), "wb") as f:
            f.write(b"\x5a" * 500)
    status, body, _ = get(VIEW.replace("rmnp", "broken"))
    text = body.decode(errors="replace")
    leaked = work in text
    report("a tile of random bytes", status == 500 and not leaked, f"status {status}, "
           f"{'server path in the reply' if leaked else 'no server path'}")


def symlinked_dataset():
    outside = os.path.join(work, "outside")
    shutil.copytree(os.path.join(datasets, "rmnp"), outside)
    os.symlink(outside, os.path.join(datasets, "linked"))
    status, _, _ = get(VIEW.replace("rmnp", "linked"))
    report("a dataset folder linked to outside the datasets folder", status == 404, f"status {status}")


def manifest_wrong_type():
    bad = os.path.join(datasets, "typed")
    shutil.copytree(os.path.join(datasets, "rmnp"), bad)
    path = os.path.join(bad, "manifest.json")
    with open(path) as f:
        m = json.load(f)
    m["generator"] = 7
    with open(path, "w") as f:
        json.dump(m, f)
    # Either route may read the key; an error must name the file and the key, never be a raw
    # json.exception text.
    held, seen = True, []
    for path in ("/v1/datasets", "/v1/datasets/typed"):
        status, body, _ = get(path)
        text = body.decode(errors="replace")
        named = "generator" in text and "manifest.json" in text
        if "json.exception" in text or (status != 200 and not named):
            held = False
        seen.append(f"{path} {status}" + ("" if status == 200 else f" ({text[:120]})"))
    report("manifest 'generator' a number", held, "; ".join(seen))


def vanished_folder():
    os.rename(datasets, datasets + ".gone")
    status, _, _ = get("/readyz")
    os.rename(datasets + ".gone", datasets)
    report("datasets folder gone", status == 503, f"/readyz {status}")


def smuggling():
    """Issue 31: a second request hidden in the body of a GET, HEAD or OPTIONS (the front read the
    length, httplib read no body, so the body was served as a request of its own), and framing
    that two parsers read differently (space before the colon, obs-fold, a coding not chunked)."""
    hidden = f"GET {VIEW} HTTP/1.1\r\nHost: x\r\n\r\n"
    cases = [(m, f"{m} /v1/datasets HTTP/1.1\r\nHost: x\r\nContent-Length: {len(hidden)}\r\n\r\n")
             for m in ("GET", "HEAD", "OPTIONS")]
    cases += [("Content-Length :", "POST /v1/flyover?dataset=rmnp HTTP/1.1\r\nHost: x\r\nContent-Length : 2\r\n\r\n{}"),
              ("obs-fold", "GET /v1/datasets HTTP/1.1\r\nHost: x\r\nX-A: 1\r\n 2\r\n\r\n"),
              ("Transfer-Encoding: gzip",
               "POST /v1/flyover?dataset=rmnp HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: gzip\r\n\r\n0\r\n\r\n")]
    for name, first in cases:
        s = connect()
        s.sendall((first + hidden).encode())
        data = read_until_closed_or(s, 4)
        s.close()
        answers = data.count(b"HTTP/1.1 ")
        status = data[9:12].decode(errors="replace")
        held = answers == 1 and (status.startswith("4") or status == "501")
        held = held and b"image/png" not in data
        report(f"smuggling, {name}", held, f"{answers} responses, first {status}, "
               f"{'a render was served' if b'image/png' in data else 'no render'}")


def range_flood():
    """Issue 31, item 3: 2000 ranges `0-` on a render were answered with a multipart body of
    2000 copies, built in memory."""
    plain = get(VIEW)[1]
    r0 = rss_mib()
    status, body, _ = get(VIEW, timeout=30, headers={"Range": "bytes=0-" + ",0-" * 1999})
    grew = rss_mib() - r0
    report("2000 ranges on a render", status == 200 and len(body) == len(plain),
           f"status {status}, {len(body) / 1e6:.1f} MB for a {len(plain) / 1e3:.0f} KB view, RSS +{grew:.0f} MiB")


def oversized_tile():
    """Issue 31, item 6: a tile PNG replaced by an 8000x8000 one was decoded on every request
    before its size was checked, and the failure was not remembered."""
    import struct, zlib

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    row = b"\0" + b"\0" * 16000  # filter byte + 8000 16-bit samples
    idat = zlib.compress(row * 8000, 9)
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 8000, 8000, 16, 0, 0, 0, 0)) +
           chunk(b"IDAT", idat) + chunk(b"IEND", b""))
    with open(os.path.join(datasets, "bigtile/L0/height/0_0.png"), "wb") as f:
        f.write(png)
    c0 = cpu_s()
    statuses = [get("/v1/datasets/bigtile/point?x=10&y=10", timeout=20)[0] for _ in range(6)]
    used = cpu_s() - c0
    report("an 8000x8000 tile, 6 /point requests", all(s == 500 for s in statuses) and used < 1.0,
           f"statuses {sorted(set(statuses))}, {used:.2f} s CPU ({len(png) // 1000} KB tile)")


def vrt_raw_band():
    """Issue 31, item 7: a VRTRawRasterBand over any local file ingested, and /point then served
    that file's bytes; a VRT source outside the VRT's folder was read too."""
    folder = os.path.join(work, "vrt")
    os.makedirs(folder, exist_ok=True)
    raw = os.path.join(folder, "raw.vrt")
    with open(raw, "w") as f:
        f.write('<VRTDataset rasterXSize="64" rasterYSize="16"><SRS>EPSG:32633</SRS>'
                '<GeoTransform>500000, 10, 0, 7000000, 0, -10</GeoTransform>'
                '<VRTRasterBand dataType="Byte" band="1" subClass="VRTRawRasterBand">'
                f'<SourceFilename relativeToVRT="0">{os.path.abspath(__file__)}</SourceFilename>'
                '<ImageOffset>0</ImageOffset><PixelOffset>1</PixelOffset><LineOffset>64</LineOffset>'
                '</VRTRasterBand></VRTDataset>')
    out = os.path.join(work, "vrt_ds")
    r = subprocess.run([binary, "ingest", raw, "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    report("a VRTRawRasterBand over a local file", r.returncode != 0,
           "ingested" if r.returncode == 0 else f"refused, exit {r.returncode}")


def open_idle(count, addresses):
    """`count` connections from 127.0.0.1..127.0.0.<addresses>, connected without blocking (past the
    backlog a connect waits for the server), none sending a byte."""
    import resource
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    if soft < count + 64:
        resource.setrlimit(resource.RLIMIT_NOFILE, (min(hard, count + 64), hard))
    conns = []
    for i in range(count):
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        s.bind((f"127.0.0.{1 + i % addresses}", 0))
        s.setblocking(False)
        s.connect_ex(("127.0.0.1", port))
        conns.append(s)
    return conns


def idle_flood():
    """Issue 31, item 5: 2000 idle connections from 20 loopback addresses filled the connection
    table (max_connections 512) and nothing idle was evicted: /healthz went unanswered until they
    timed out."""
    conns = open_idle(2000, 20)
    time.sleep(0.5)
    answered, worst = 0, 0.0
    for _ in range(6):
        status, _, t = get("/healthz", timeout=2)
        answered += status == 200
        worst = max(worst, t)
        time.sleep(0.3)
    for s in conns:
        s.close()
    report("2000 idle connections from 20 addresses, /healthz", answered == 6,
           f"{answered} of 6 probes answered, worst {worst:.2f} s")


def emfile():
    """Issue 31, item 5: with RLIMIT_NOFILE at 64 (lowered on the running server) and 200
    connections, accept4 failed with EMFILE while the listening socket stayed readable: the poll
    thread spun."""
    import resource
    soft, hard = resource.prlimit(server.pid, resource.RLIMIT_NOFILE)
    resource.prlimit(server.pid, resource.RLIMIT_NOFILE, (64, hard))
    try:
        conns = open_idle(200, 20)
        time.sleep(0.5)
        c0 = cpu_s()
        time.sleep(2)
        used = cpu_s() - c0
        status, _, t = get(VIEW, timeout=5)  # while the 200 are open
        for s in conns:
            s.close()
    finally:
        resource.prlimit(server.pid, resource.RLIMIT_NOFILE, (soft, hard))
    time.sleep(0.5)
    after, _, _ = get(VIEW, timeout=10)
    report("200 connections at RLIMIT_NOFILE 64", used < 0.5 and status == 200 and after == 200,
           f"{used:.2f} s CPU in 2 s; a render during: {status} in {t:.2f} s, after: {after}")


def slow_bodies(count=60, seconds=4):
    """Issue 31, item 4 and its third pass: `count` connections from one address trickle POST bodies
    a byte a second, half with Content-Length 100000 and half chunked (the chunked ones were still
    read on a worker: 60 of them held every worker); /healthz must keep answering."""
    head = "POST /v1/flyover?dataset=rmnp HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
    socks = []
    for i in range(count):
        try:
            s = connect()
            s.sendall((head + ("Content-Length: 100000\r\n\r\n{" if i % 2 == 0 else
                               "Transfer-Encoding: chunked\r\n\r\n1\r\n{\r\n")).encode())
            socks.append((s, i % 2 == 1))
        except OSError:
            pass
    stop = threading.Event()

    def drip():
        while not stop.wait(1):
            for s, chunked in socks:
                try:
                    s.send(b"1\r\n \r\n" if chunked else b" ")
                except OSError:
                    pass

    t = threading.Thread(target=drip)
    t.start()
    worst = health_worst(seconds)
    stop.set()
    t.join()
    for s, _ in socks:
        s.close()
    report(f"{len(socks)} slow bodies from one address (half chunked), /healthz", worst < 1,
           f"worst /healthz {worst:.2f} s" if worst < 99 else "a /healthz probe unanswered in 2 s")


def idle_hold(count=200, seconds=10):
    """The soak's idle share: `count` connections from 20 addresses that send nothing, held for
    `seconds` (below max_connections, so no normal client is evicted for them)."""
    conns = open_idle(count, 20)
    time.sleep(seconds)
    for s in conns:
        s.close()
    status, _, t = get("/healthz", timeout=5)
    report(f"{count} idle connections for {seconds} s, then /healthz", status == 200, f"{status} in {t:.2f} s")


def hostile_loop(seconds):
    """scripts/soak.sh's hostile share: smuggling attempts, slow bodies, Range floods and idle
    connections, each kind in a loop of its own (a second between rounds) for `seconds`; each
    round's outcome is a line of the log."""
    end = time.monotonic() + seconds

    def run(attack):
        while time.monotonic() < end:
            try:
                attack()
            except Exception as e:  # the soak goes on; the round is logged as broken
                report(getattr(attack, "__name__", "attack"), False, f"raised {e!r}")
            time.sleep(1)

    threads = [threading.Thread(target=run, args=(a,))
               for a in (smuggling, lambda: slow_bodies(30, 3), range_flood, idle_hold)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


if against:
    hostile_loop(float(opts["--seconds"]))
    sys.exit(0)

# VOXEL_ATTACKS=name,name runs only those (the function names below).
only = set(filter(None, os.environ.get("VOXEL_ATTACKS", "").split(",")))
try:
    for attack in (slowloris, header_flood, one_lock, pipelining, lambda: huge_length(10**12, "1e12"),
                   lambda: huge_length(10**9, "1e9"), bad_utf8_name, tiny_fov, idle_keepalive, close_after_error,
                   nul_in_value, broken_tiles, symlinked_dataset, manifest_wrong_type, vanished_folder,
                   flyover_outlives_client, smuggling, range_flood, oversized_tile,
                   vrt_raw_band, slow_bodies, idle_flood, emfile):
        if server.poll() is not None:
            report("server alive", False, f"exited with {server.returncode}")
            break
        if only and getattr(attack, "__name__", "") not in only:
            continue
        attack()
finally:
    server.send_signal(signal.SIGKILL)
    server.wait()
    shutil.rmtree(work, ignore_errors=True)
print(f"== {sum(results)} of {len(results)} held")
sys.exit(0 if all(results) else 1)
