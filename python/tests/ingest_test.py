"""voxel.ingest(): the CLI's options as keywords, its checks, a dataset that renders."""
import numpy as np
import pytest

import voxel
from conftest import SOURCE

DEM = str(SOURCE / "data/rmnp_dem.tif")  # 152 x 187 samples: an ingest of a second or so


def test_ingest_writes_a_dataset_that_renders(tmp_path):
    out = tmp_path / "rmnp"
    summary = voxel.ingest(DEM, out=str(out), hillshade="multidirectional", lod_height="mean", tile=64,
                           resolution="dem")
    assert summary["dataset"] == str(out)
    ds = voxel.open(str(out))
    assert ds.manifest["tile_size"] == 64 and (ds.width, ds.height) == (summary["width"], summary["height"])
    img = ds.render(x=ds.width / 2, y=ds.height, alt=5000, width=64, height=40)
    assert np.asarray(img).std() > 0


def test_ingest_refuses_an_existing_out_without_force(tmp_path):
    out = tmp_path / "d"
    voxel.ingest(DEM, out=str(out), resolution="dem", color="shade")
    with pytest.raises(ValueError, match="already exists"):
        voxel.ingest(DEM, out=str(out))
    voxel.ingest(DEM, out=out, force=True, resolution="dem", shadows=False)  # a PathLike, a False flag


def test_unknown_option_raises_type_error(tmp_path):
    with pytest.raises(TypeError, match="'colour'"):
        voxel.ingest(DEM, out=str(tmp_path / "d"), colour="tint")
    with pytest.raises(TypeError, match="'json'"):  # the CLI's own flags are not ingest options
        voxel.ingest(DEM, out=str(tmp_path / "d"), json=True)


@pytest.mark.parametrize("kwargs,name", [
    (dict(bits=12), "bits"),
    (dict(tile=8), "tile"),
    (dict(hillshade="sunny"), "hillshade"),
    (dict(resolution="fine"), "resolution"),
    (dict(force="yes"), "force"),
    (dict(altitude=True), "altitude"),
])
def test_bad_option_value_raises_value_error_naming_it(tmp_path, kwargs, name):
    with pytest.raises(ValueError, match=name):
        voxel.ingest(DEM, out=str(tmp_path / "d"), **kwargs)
    assert not (tmp_path / "d").exists()


def test_missing_out_and_bad_dem(tmp_path):
    with pytest.raises(ValueError, match="out"):
        voxel.ingest(DEM)
    with pytest.raises(ValueError, match="nothing.tif"):
        voxel.ingest(str(tmp_path / "nothing.tif"), out=str(tmp_path / "d"))
