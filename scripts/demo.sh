#!/usr/bin/env bash
# The main job on the data shipped in data/: builds, ingests the demo DEMs into datasets, renders
# stills and a short flyover (PNG frames and an MP4), starts the server and renders a view through it. Prints where
# everything is. Usage: bash scripts/demo.sh   (PORT=8080 by default)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target voxel
VOXEL=$ROOT/build/app/voxel
OUT=$ROOT/out
mkdir -p "$OUT/stills" "$OUT/datasets"

echo "== ingest"
"$VOXEL" ingest data/rmnp_dem.tif --imagery data/rmnp_rgb.tif --out "$OUT/datasets/rmnp" --force
"$VOXEL" ingest data/longyearbyen_DEM_1995.tif --out "$OUT/datasets/longyearbyen" --force
"$VOXEL" info "$OUT/datasets/rmnp"

echo "== stills"
# RMNP: warped to UTM 13N, 250 x 307 cells of ~143 m (the imagery's cell, docs/ingest.md); from
# the south, looking north (the view of the 153 x 188 grid of ~234 m before, scaled to the cells).
RMNP_VIEW=(--x 122.5 --y 326.6 --alt 5000 --heading 0 --pitch -10 --fov 75 --width 1280 --height 720 --distance 490)
"$VOXEL" render --dataset "$OUT/datasets/rmnp" "${RMNP_VIEW[@]}" --exaggeration 1.5 --quality high \
  --out "$OUT/stills/rmnp_high.png"
"$VOXEL" render --dataset "$OUT/datasets/rmnp" "${RMNP_VIEW[@]}" --exaggeration 1.5 --quality fast \
  --out "$OUT/stills/rmnp_fast.png"
# The same valleys flooded to a lake at 2900 m (water at a render-time sea level, docs/camera.md).
"$VOXEL" render --dataset "$OUT/datasets/rmnp" "${RMNP_VIEW[@]}" --exaggeration 1.5 --quality balanced \
  --sea-level 2900 --out "$OUT/stills/rmnp_lake.png"
# Longyearbyen: 1332 x 985 cells of 20 m; from the south edge, looking north.
"$VOXEL" render --dataset "$OUT/datasets/longyearbyen" --x 700 --y 1000 --alt 1100 --heading 350 --pitch -12 \
  --fov 75 --width 1280 --height 720 --distance 1500 --quality high --out "$OUT/stills/longyearbyen_high.png"

echo "== flyover"
# PNG frames (resumable) and an H.264 MP4 of the same frames, encoded as they render.
"$VOXEL" flyover config/flyover/demo_rmnp.json --dataset "$OUT/datasets/rmnp" --out "$OUT/flyover" \
  --video "$OUT/flyover.mp4" --frames-png

echo "== server"
PORT=${PORT:-8080}
"$VOXEL" serve --config config/voxel.json --port "$PORT" --datasets "$OUT/datasets" >"$OUT/server.log" 2>&1 &
SERVER=$!
for _ in $(seq 1 50); do curl -fs "http://127.0.0.1:$PORT/readyz" >/dev/null 2>&1 && break; sleep 0.2; done
curl -fsS -o "$OUT/stills/longyearbyen_http.png" \
  "http://127.0.0.1:$PORT/v1/render?dataset=longyearbyen&x=700&y=1000&alt=1100&heading=350&pitch=-12&fov=75&width=960&height=540&distance=1500&quality=balanced"

echo
echo "stills:   $OUT/stills/ ($(ls "$OUT/stills" | tr '\n' ' '))"
echo "flyover:  $OUT/flyover/ (frames, frames.json, contact sheet)"
echo "video:    $OUT/flyover.mp4 (H.264)"
echo "datasets: $OUT/datasets/"
echo "API docs: http://127.0.0.1:$PORT/docs"
echo "server:   http://127.0.0.1:$PORT/  (viewer; pid $SERVER, log $OUT/server.log; stop with: kill $SERVER)"
