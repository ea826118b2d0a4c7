#!/usr/bin/env bash
# sha256 of every file of a dataset, one "digest  relative/path" line each (sorted by path, the store's last); the
# texel store's files (.tilestore/*.texels) from byte 4096 on, since their header holds the key of
# the manifest they were stamped with (inode, mtime: different for any two ingests). Two datasets
# are byte-identical when `diff <(dataset_digest.sh A) <(dataset_digest.sh B)` prints nothing
# (docs/ingest.md, "Counted": how every change of issue 27 was checked).
# Usage: bench/scripts/dataset_digest.sh DATASET_DIR
set -euo pipefail
dir="${1:?usage: dataset_digest.sh DATASET_DIR}"
cd "$dir"
find . -type f ! -name '*.texels' -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum
find . -type f -name '*.texels' | LC_ALL=C sort | while read -r f; do
  printf '%s  %s (after 4096)\n' "$(tail -c +4097 "$f" | sha256sum | cut -d' ' -f1)" "$f"
done
