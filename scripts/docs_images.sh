#!/usr/bin/env bash
# Regenerates the pictures of issue 13 in docs/images with the real tools: frame 30 of the orbit
# example config/flyover/orbit_rmnp.json (voxel flyover) and a screenshot of the viewer (voxel serve
# + headless Chromium, tests/server/screenshot_viewer.mjs), both on the RMNP dataset of data/, and
# the drape at the imagery's resolution (issue 26: the default --resolution imagery, 1.63x the
# DEM's samples per axis) seen from the south-east (voxel render), README's RMNP still (the
# view of scripts/demo.sh at 960 x 540) and its labelled still (issue 29).
# Usage: bash scripts/docs_images.sh [BUILD_DIR]   (after building voxel)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/serve_port.sh
BUILD=${1:-build}
VOXEL=$BUILD/app/voxel
work=$(mktemp -d /tmp/voxel-docs-images-XXXXXX)
serve_pid=""
cleanup() { [[ -n "$serve_pid" ]] && kill "$serve_pid" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
"$VOXEL" ingest data/rmnp_dem.tif --imagery data/rmnp_rgb.tif --out "$work/datasets/rmnp" -q --progress none
"$VOXEL" flyover config/flyover/orbit_rmnp.json --dataset "$work/datasets/rmnp" --out "$work/orbit" --frames 30-30 -q
cp "$work/orbit/frame_00030.png" docs/images/orbit_frame.png
"$VOXEL" render --dataset "$work/datasets/rmnp" --lon -105.66 --lat 40.25 --alt 1500 --alt-ref agl --heading 330 \
  --pitch -20 --width 640 --height 360 --out docs/images/rmnp_drape.png -q
"$VOXEL" render --dataset "$work/datasets/rmnp" --x 122.5 --y 326.6 --alt 5000 --heading 0 --pitch -10 --fov 75 \
  --width 960 --height 540 --distance 490 --exaggeration 1.5 --quality high --out docs/images/rmnp.png -q
# Issue 29: a labelled still with a north arrow and a scale bar (summits from USGS GNIS).
"$VOXEL" render --dataset "$work/datasets/rmnp" --lon -105.62 --lat 40.19 --alt 2500 --alt-ref agl --heading 340 \
  --pitch -18 --fov 60 --width 800 --height 450 --distance 400 --quality high \
  --label "Longs Peak@40.2550,-105.6155" --label "Mount Meeker@40.2484,-105.6053" \
  --label "Chiefs Head Peak@40.2430,-105.6432" --label "Hallett Peak@40.3052,-105.6853" \
  --north-arrow --scale-bar --title "Rocky Mountain National Park" --out docs/images/rmnp_labels.png -q
"$VOXEL" serve --bind 127.0.0.1 --port 0 --datasets "$work/datasets" -q >"$work/serve.out" 2>&1 &
serve_pid=$!
port=$(serve_port "$work/serve.out")
(cd tests/server && { [[ -d node_modules/playwright-core ]] || npm ci --no-audit --no-fund --loglevel=error; } &&
  node screenshot_viewer.mjs "http://127.0.0.1:$port" "$OLDPWD/docs/images/viewer.png")
ls -la docs/images/orbit_frame.png docs/images/rmnp_drape.png docs/images/rmnp.png docs/images/rmnp_labels.png docs/images/viewer.png
