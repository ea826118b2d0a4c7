#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the demo need.
# Idempotent: installs only what is missing; runs `apt-get update` at most once.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git ca-certificates ccache
  libpng-dev zlib1g-dev
  libcli11-dev nlohmann-json3-dev
  libgdal-dev gdal-bin libgeographiclib-dev
  libcpp-httplib-dev libarchive-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nginx-light wrk chromium unzip curl gnuplot-nox time jq bc
  help2man python3-yaml
  # FFmpeg's libraries encode flyover videos (mp4/webm/gif); ffmpeg (ffprobe) checks them in tests
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev ffmpeg
  # issue 9: the encoders (ISA-L and libdeflate PNG, TurboJPEG, WebP), pngcheck for the PNG test,
  # python3 for bench/scripts/mixed_load.py
  libisal-dev libdeflate-dev libturbojpeg0-dev libwebp-dev pngcheck python3
  # clang with libFuzzer (libclang-rt): the fuzz targets (scripts/fuzz.sh, issue 11)
  clang libclang-rt-14-dev
  # the format check of the test command (scripts/check_format.sh, .clang-format)
  clang-format
  # a one-node Slurm cluster on 127.0.0.1 for the partitioned ingest's test (tests/ingest/slurm_array.sh)
  slurm-wlm munge
  # issue 29: overlay text (labels, title, scale bar) with FreeType in DejaVu Sans
  libfreetype-dev fonts-dejavu-core
  # issue 30: the Python module (python/, pybind11) and its tests (pytest, numpy; Debian's python3)
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js with npm drives the viewer test (playwright-core); any Node >= 18 does.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  echo "deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "deps: all packages present"
fi
