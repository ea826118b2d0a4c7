"""`cmake --install BUILD --prefix P` puts the module into P's site-packages (python/CMakeLists.txt)."""
import os
import subprocess
import sys
from pathlib import Path

import pytest


def test_installed_module_imports_from_the_prefix(tmp_path, rmnp):
    build = os.environ.get("VOXEL_BUILD_DIR")
    site = os.environ.get("VOXEL_PYTHON_INSTALL_DIR")
    if not build or not site:
        pytest.skip("VOXEL_BUILD_DIR / VOXEL_PYTHON_INSTALL_DIR not set: run through ctest")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix), "--component", "python"], check=True,
                   capture_output=True)
    modules = list((prefix / site).glob("voxel*.so"))
    assert len(modules) == 1, f"no voxel module in {prefix / site}"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(prefix / site)  # any prefix but /usr/local needs it (README)
    code = ("import sys, voxel; ds = voxel.open(sys.argv[1]); img = ds.render(x=75, y=200, alt=5000, width=32, "
            "height=20); print(voxel.__file__, img.shape)")
    run = subprocess.run([sys.executable, "-c", code, str(rmnp)], env=env, cwd=tmp_path, capture_output=True,
                         text=True, check=True)
    assert run.stdout.startswith(str(modules[0])) and "(20, 32, 3)" in run.stdout
