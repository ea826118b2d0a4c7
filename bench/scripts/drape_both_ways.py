#!/usr/bin/env python3
"""The drape at the imagery's resolution, both ways of issue 26 (docs/ingest.md, Resolution).

Usage: /usr/bin/python3 bench/scripts/drape_both_ways.py [--voxel build/app/voxel]
           [--data ../shared/data] [--out out/drape_both_ways] [--rounds 5] [--frames 5]

Olinda (111 x 111 DEM of 90 m, Landsat 7 of 28.5 m, --bands 3,2,1) ingested three ways:
- dem:    `--resolution dem`, the imagery squeezed onto the DEM's grid (before issue 26);
- finer:  the default `--resolution imagery`, one grid at the imagery's cell, heights cubic;
- split:  colour tiles at the imagery's cell over height tiles at the DEM's, emulated: a dataset
          on the finer grid whose heights are the DEM sampled the way a reader of coarse height
          tiles samples them (gdalwarp -r near for `fast`, which reads nearest samples; -r bilinear
          for `balanced`, `high` and `reference`, which read bilinear ones; the renderer's own
          bilinear read between those samples is then exact wherever a fine cell lies inside one
          DEM cell), with the finer dataset's colour tiles copied in (the same fine colour).
          Its pixels are the split layout's; its time is a lower bound of the split layout's (the
          split sweep steps at the colour's resolution too, and reads a height and a colour where
          this one reads one texel); its memory is counted from the split layout's tile sizes.

Each dataset is rendered with every preset and `reference` at one view; the error is the mean
absolute error over the channels (MAE, 0..255) against the finer grid's `reference` image and
against the same dataset's own `reference`. Time: `voxel bench --threads 1` CPU ms per frame
(median of --frames after a warm-up), the variants of each preset interleaved in a shuffled order
each round so that the load of other processes falls on all alike; the table gives the median over
rounds and the load average seen. Memory: decoded bytes over all levels (tile PNGs: 2 bytes of
height and 3 of colour a sample) and the sweep's texels (8 bytes a sample; split: 4 of colour a
colour sample plus 4 of height a height sample).
"""
import argparse
import glob
import json
import os
import random
import shutil
import statistics
import subprocess

import numpy as np
from osgeo import gdal

gdal.UseExceptions()

VIEW = ["--lon", "-34.87", "--lat", "-8.035", "--alt", "600", "--heading", "0", "--pitch", "-25",
        "--width", "480", "--height", "270"]
PRESETS = ["fast", "balanced", "high"]
SAMPLING = {"fast": "near", "balanced": "bilinear", "high": "bilinear", "reference": "bilinear"}


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        raise SystemExit(" ".join(cmd) + " failed:\n" + r.stdout)
    return r.stdout


def manifest(ds):
    with open(os.path.join(ds, "manifest.json")) as f:
        return json.load(f)


def level_samples(m):
    """Samples over all levels: level k halves each side k times, rounding up."""
    w, h, total = m["width"], m["height"], 0
    for _ in range(m["levels"]):
        total += w * h
        w, h = (w + 1) // 2, (h + 1) // 2
    return total


def make_split(voxel, dem, fine, out, resampling):
    """The split layout's pixels: DEM heights sampled onto the finer grid, the finer colour."""
    m = manifest(fine)
    x0, dx, _, y0, _, dy = m["geotransform"]
    w, h = m["width"], m["height"]
    tif = out + ".tif"
    run(["gdalwarp", "-q", "-overwrite", "-r", resampling, "-ot", "Float32", "-te", repr(x0), repr(y0 + h * dy),
         repr(x0 + w * dx), repr(y0), "-ts", str(w), str(h), dem, tif])
    shutil.rmtree(out, ignore_errors=True)
    run([voxel, "ingest", tif, "--resolution", "dem", "--out", out, "--force"])
    s = manifest(out)
    for key in ("width", "height", "tile_size", "levels"):
        if s[key] != m[key]:
            raise SystemExit(f"{out}: {key} {s[key]} differs from the finer grid's {m[key]}")
    if any(abs(u - v) > 1e-6 * abs(m["geotransform"][1]) for u, v in zip(s["geotransform"], m["geotransform"])):
        raise SystemExit(f"{out}: geotransform {s['geotransform']} differs from {m['geotransform']}")
    for tile in glob.glob(os.path.join(fine, "L*", "color", "*.png")):
        shutil.copyfile(tile, os.path.join(out, os.path.relpath(tile, fine)))
    # The texels ingest packed hold the tint colour: the renderer rebuilds them from the PNGs.
    shutil.rmtree(os.path.join(out, ".tilestore"), ignore_errors=True)


def image(path):
    return gdal.Open(path).ReadAsArray().astype(np.int32)


def mae(a, b):
    return float(np.abs(image(a) - image(b)).mean())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--voxel", default="build/app/voxel")
    ap.add_argument("--data", default="../shared/data")
    ap.add_argument("--out", default="out/drape_both_ways")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=5)
    a = ap.parse_args()
    voxel = os.path.abspath(a.voxel)
    dem = os.path.join(a.data, "geotiff", "olinda_dem_utm25s.tif")
    img = os.path.join(a.data, "geotiff", "olinda_L7_ETMs.tif")
    os.makedirs(a.out, exist_ok=True)
    ds = {k: os.path.join(a.out, k) for k in ("dem", "finer", "split_near", "split_bilinear")}
    for name, res in (("dem", "dem"), ("finer", "imagery")):
        run([voxel, "ingest", dem, "--imagery", img, "--bands", "3,2,1", "--resolution", res, "--out", ds[name],
             "--force"])
    make_split(voxel, dem, ds["finer"], ds["split_near"], "near")
    make_split(voxel, dem, ds["finer"], ds["split_bilinear"], "bilinear")

    def variant(way, q):  # the dataset a way renders with preset q
        return ds[way] if way in ("dem", "finer") else ds["split_" + SAMPLING[q]]

    ways = ["finer", "split", "dem"]
    png = {}
    for way in ways:
        for q in PRESETS + ["reference"]:
            png[way, q] = os.path.join(a.out, f"{way}_{q}.png")
            run([voxel, "render", "--dataset", variant(way, q), "--quality", q, *VIEW, "--out", png[way, q]])

    cpu, steps, loads = {}, {}, []
    for _ in range(a.rounds):
        loads.append(os.getloadavg()[0])
        order = [(way, q) for q in PRESETS for way in ways]
        random.shuffle(order)
        for way, q in order:
            out = run([voxel, "bench", "--dataset", variant(way, q), "--quality", q, *VIEW, "--threads", "1",
                       "--frames", str(a.frames)])
            j = json.loads(out.strip().splitlines()[-1])
            cpu.setdefault((way, q), []).append(j["cpu_ms_median"])
            steps[way, q] = j["column_steps"]
    ref_order = ways[:]
    random.shuffle(ref_order)
    for way in ref_order:  # reference once each: it is the slow one
        out = run([voxel, "bench", "--dataset", variant(way, "reference"), "--quality", "reference", *VIEW,
                   "--threads", "1", "--frames", "1"])
        cpu[way, "reference"] = [json.loads(out.strip().splitlines()[-1])["cpu_ms_median"]]
        steps[way, "reference"] = None
    loads.append(os.getloadavg()[0])

    mf, md = manifest(ds["finer"]), manifest(ds["dem"])
    fine_n, dem_n = level_samples(mf), level_samples(md)
    mem = {"finer": (5 * fine_n, 8 * fine_n), "split": (3 * fine_n + 2 * dem_n, 4 * fine_n + 4 * dem_n),
           "dem": (5 * dem_n, 8 * dem_n)}

    print(f"finer grid {mf['width']} x {mf['height']} ({mf['levels']} levels, {fine_n} samples), "
          f"DEM grid {md['width']} x {md['height']} ({md['levels']} levels, {dem_n} samples); "
          f"view 480 x 270; {a.rounds} rounds of {a.frames} frames; load average (1 min) "
          f"{min(loads):.1f}-{max(loads):.1f} on {os.cpu_count()} cores")
    print()
    print("| way | preset | CPU ms/frame, 1 thread (median; min-max of rounds) | column steps "
          "| MAE vs finer grid's reference | MAE vs its own reference | decoded tile bytes | texel bytes |")
    print("|---|---|---|---|---|---|---|---|")
    for q in PRESETS + ["reference"]:
        for way in ways:
            c = cpu[way, q]
            t = f"{statistics.median(c):.1f} ({min(c):.1f}-{max(c):.1f})" if len(c) > 1 else f"{c[0]:.0f} (once)"
            st = steps[way, q] if steps[way, q] is not None else "-"
            own = mae(png[way, q], png[way, "reference"])
            print(f"| {way} | {q} | {t} | {st} | {mae(png[way, q], png['finer', 'reference']):.2f} | {own:.2f} "
                  f"| {mem[way][0]} | {mem[way][1]} |")


if __name__ == "__main__":
    main()
