# shellcheck shell=bash
# Sourced by check_install.sh and check_package.sh with their arguments (BUILD_DIR SOURCE_DIR
# BUILD_VOXEL_BINARY): sets build, src and build_voxel, installs BUILD into a fresh $prefix
# (removed on exit) and sets fail=0. expect_installed FILE... prints FAIL and sets fail=1 for each
# FILE (relative to the prefix) that is not there.
build=$(realpath "$1") src=$(realpath "$2") build_voxel=$(realpath "$3")
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
fail=0
expect_installed() {
  local f
  for f in "$@"; do [[ -e "$prefix/$f" ]] || { echo "FAIL: $f not installed"; fail=1; }; done
}
