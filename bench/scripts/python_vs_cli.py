#!/usr/bin/env python3
"""A render from Python beside `voxel render` (docs/performance.md, Python module).

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/scripts/python_vs_cli.py BUILD_VOXEL DATASET [ROUNDS]

Each round, in alternation so that load from other processes falls on both: one
Dataset.render() + Image.save() in this process (the dataset opened once, before the rounds),
then one `voxel render --out` process (its wall time: start, open, render, PNG). Prints the
medians, whether the pixels are equal (np.array_equal of the arrays, the CLI's PNG read back
with voxel.read_png) and the load average over the run.
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import voxel

CAMERA = dict(x=75, y=200, alt=5000, heading=0, pitch=-10, fov=75, width=960, height=540, distance=300,
              exaggeration=1.5, quality="balanced")


def main():
    binary, dataset = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 15
    flags = [a for k, v in CAMERA.items() for a in ("--" + k, str(v))]
    ds = voxel.open(dataset)
    ds.render(**CAMERA)  # the tiles in the cache, as the CLI's page cache holds its files
    py_ms, py_render_ms, cli_ms = [], [], []
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(rounds):
            t = time.perf_counter()
            img = ds.render(**CAMERA)
            py_render_ms.append((time.perf_counter() - t) * 1e3)
            img.save(os.path.join(tmp, "py.png"))
            py_ms.append((time.perf_counter() - t) * 1e3)
            t = time.perf_counter()
            subprocess.run([binary, "render", "--dataset", dataset, "--out", os.path.join(tmp, "cli.png"), "-q"]
                           + flags, check=True)
            cli_ms.append((time.perf_counter() - t) * 1e3)
        same = np.array_equal(np.asarray(img), np.asarray(voxel.read_png(os.path.join(tmp, "cli.png"))))
        same_file = open(os.path.join(tmp, "py.png"), "rb").read() == open(os.path.join(tmp, "cli.png"), "rb").read()
    med = statistics.median
    print(f"camera {CAMERA}")
    print(f"pixels equal: {same}; PNG files equal: {same_file}")
    print(f"python render: {med(py_render_ms):.1f} ms; render + save: {med(py_ms):.1f} ms; "
          f"voxel render process: {med(cli_ms):.1f} ms; ratio cli / python {med(cli_ms) / med(py_ms):.2f} "
          f"(medians of {rounds} interleaved rounds; load average {load0:.1f} -> {os.getloadavg()[0]:.1f}, 2 cores)")


if __name__ == "__main__":
    main()
