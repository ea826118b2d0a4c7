"""Fixtures of the voxel module's tests: the CLI (VOXEL_BINARY), the demo dataset it ingests.

ctest (python/CMakeLists.txt) runs these with the interpreter the module is built for and puts
the build tree's module first on PYTHONPATH.
"""
import os
import subprocess
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("VOXEL_SOURCE_DIR", Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def voxel_binary():
    path = os.environ.get("VOXEL_BINARY")
    if not path or not Path(path).exists():
        pytest.skip("VOXEL_BINARY (the voxel CLI) is not set: run through ctest")
    return path


@pytest.fixture(scope="session")
def rmnp(tmp_path_factory, voxel_binary):
    """The demo dataset (data/rmnp_*.tif, README), ingested by the CLI."""
    out = tmp_path_factory.mktemp("datasets") / "rmnp"
    subprocess.run([voxel_binary, "ingest", str(SOURCE / "data/rmnp_dem.tif"), "--imagery",
                    str(SOURCE / "data/rmnp_rgb.tif"), "--out", str(out), "-q"], check=True)
    return out


def cli_render(voxel_binary, dataset, out, **keywords):
    """`voxel render --dataset DATASET --out OUT --KEY VALUE...` (keywords spelt as the flags with _)."""
    flags = dict(keywords)
    args = [voxel_binary, "render", "--dataset", str(dataset), "--out", str(out), "-q"]
    if "look_at_x" in flags:  # the CLI's one flag --look-at X,Y
        args += ["--look-at", f"{flags.pop('look_at_x')},{flags.pop('look_at_y')}"]
    for key, value in flags.items():
        args += ["--" + key.replace("_", "-"), str(value)]
    subprocess.run(args, check=True)
    return out
