#!/usr/bin/env bash
# A partitioned ingest on a real Slurm cluster against one process (issue 27; not a ctest test,
# docs/scale.md): the Longyearbyen DEM repeated 6 x 8 times (7992 x 7880, make_mosaic_vrt.py),
# ingested by one `voxel ingest` and by the plan, PARTS parts as a Slurm job array (two workers:
# the one-node cluster of tests/ingest/slurm_array.sh, two CPUs, one a task, so two parts run at
# once) and the finish. ROUNDS rounds, interleaved (one process, Slurm, one process, ...). Prints
# per round the one process's wall time, the plan's and the Slurm jobs' (submission to the finish's
# end, polled every 0.5 s; the daemons' start is not counted) and whether the two datasets are
# byte for byte equal (sha256 of every file but the texel store's, whose header names the
# manifest's inode) and, where not, how many files differ. Needs root (slurmd, as the test) and slurm-wlm + munge (scripts/deps.sh).
# Takes about 4 x the one-process ingest a round (~1 minute a round on a quiet 2-core machine).
# Usage: [ROUNDS=2] [PARTS=2] [NX=6 NY=8] bench/scripts/bench_slurm_vs_one.sh [VOXEL_BINARY] [SCRATCH_DIR]
set -euo pipefail
bench=bench_slurm_vs_one
# shellcheck source=ingest_bench_setup.sh
source "$(dirname "$0")/ingest_bench_setup.sh" "$@"
rounds="${ROUNDS:-2}" parts="${PARTS:-2}" nx="${NX:-6}" ny="${NY:-8}"  # NX, NY: a smaller check
vrt="$scratch/mosaic_${nx}x${ny}.vrt"
/usr/bin/python3 "$here/make_mosaic_vrt.py" "$src" "$nx" "$ny" "$vrt" >&2
voxel="$(realpath "$voxel")"
hashes() { (cd "$1" && find . -type f ! -name '*.texels' | sort | xargs sha256sum); }

printf '%-6s %14s %10s %14s %16s %14s\n' "round" "one process s" "plan s" "slurm jobs s" "plan + slurm s" "same bytes"
for ((r = 1; r <= rounds; ++r)); do
  rm -rf "$scratch/one" "$scratch/parts" "$scratch/.parts.parts"
  read -r one _ < <(measure "$voxel" ingest "$vrt" --out "$scratch/one" --allow-vrt-sources -q)
  read -r plan _ < <(measure "$voxel" ingest "$vrt" --out "$scratch/parts" --parts "$parts" --allow-vrt-sources --plan)
  VOXEL_SLURM_WAIT_S=1800 bash "$root/tests/ingest/slurm_array.sh" "$root/docker/slurm/ingest-array.sbatch" \
    "$voxel" "$vrt" "$scratch/parts" "$parts" --allow-vrt-sources -q > "$scratch/slurm.log" 2>&1 || { cat "$scratch/slurm.log" >&2; exit 1; }
  jobs=$(sed -n 's/^slurm: jobs took \([0-9.]*\) s.*/\1/p' "$scratch/slurm.log")
  differ=$(diff <(hashes "$scratch/one") <(hashes "$scratch/parts") | grep -c '^<' || true)
  [[ $differ == 0 ]] && same=yes || same="no ($differ files)"
  printf '%-6s %14s %10s %14s %16.2f %14s\n' "$r" "$one" "$plan" "$jobs" "$(echo "$plan + $jobs" | bc -l)" "$same"
done
echo "(input $(gdalinfo "$vrt" | awk '/^Size is/ {print $3 $4}'), $parts parts; machine: $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg))"
