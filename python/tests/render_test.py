"""Dataset.render(): the CLI's pixels for the same camera, its checks, depth, PNG, threads."""
import json
import threading

import numpy as np
import pytest

import voxel
from conftest import cli_render

# The demo's view (scripts/demo.sh, tests/install/check_install.sh) and two more: water and
# curvature, a look-at point with a tolerance, and nothing but the size (every other default).
CAMERAS = [
    dict(x=75, y=200, alt=5000, heading=0, pitch=-10, fov=75, width=320, height=180, distance=300,
         exaggeration=1.5, quality="fast"),
    dict(x=40.5, y=120.25, alt=4300, heading=135, pitch=-20, width=200, height=120, sea_level=3300,
         water="204060", curvature="off", sky="87CEEB", fog=250, quality="high"),
    dict(x=20, y=30, alt=200, alt_ref="agl", look_at_x=150, look_at_y=200, width=160, height=100,
         tolerance=0.5, quality="balanced"),
    dict(width=128, height=96),
]


@pytest.fixture(scope="module")
def ds(rmnp):
    return voxel.open(str(rmnp))


@pytest.mark.parametrize("camera", CAMERAS, ids=["demo", "water", "look_at", "defaults"])
def test_pixels_equal_the_cli(ds, rmnp, voxel_binary, tmp_path, camera):
    img = ds.render(**camera)
    cli = voxel.read_png(str(cli_render(voxel_binary, rmnp, tmp_path / "cli.png", **camera)))
    assert img.pixels.shape == (camera["height"], camera["width"], 3)
    assert img.pixels.dtype == np.uint8
    assert np.array_equal(np.asarray(img), np.asarray(cli))
    assert img.pixels.std() > 0  # a view of terrain, not one flat colour
    assert img.pose["dataset"]["name"] == str(rmnp) and img.pose["camera"]["width"] == camera["width"]
    # save() writes the CLI's PNG: the same encoder and level and pose, so the same bytes.
    img.save(str(tmp_path / "py.png"))
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_array_api(ds):
    img = ds.render(x=75, y=200, alt=5000, width=32, height=20, quality="fast")
    a = np.asarray(img)
    assert a.shape == (20, 32, 3) and a.dtype == np.uint8
    assert np.shares_memory(a, img.pixels)  # a view, no copy
    assert img.depth is None
    assert (img.width, img.height, img.shape) == (32, 20, (20, 32, 3))
    assert np.asarray(img, dtype=np.float32).dtype == np.float32


def test_depth(ds):
    img = ds.render(x=75, y=200, alt=5000, pitch=-10, width=64, height=40, distance=300, quality="fast", depth=True)
    assert img.depth.shape == (40, 64) and img.depth.dtype == np.float32
    ground = np.isfinite(img.depth)
    assert ground[-1].all() and not ground[0].all()  # ground at the bottom, sky at the top
    assert (img.depth[ground] > 0).all() and (img.depth[ground] <= 300).all()  # within the draw distance


def test_repr_png(ds):
    png = ds.render(x=75, y=200, alt=5000, width=48, height=32)._repr_png_()
    assert isinstance(png, bytes) and png.startswith(b"\x89PNG\r\n\x1a\n")


def test_manifest_and_properties(ds, rmnp):
    manifest = json.loads((rmnp / "manifest.json").read_text())
    assert ds.manifest["width"] == manifest["width"] == ds.width
    assert ds.manifest["height"] == manifest["height"] == ds.height
    assert ds.name == "rmnp" and ds.georeferenced and ds.epsg == 32613  # UTM 13N (data/README.md)
    low, high = ds.height_range_m
    assert 2200 < low < high < 4300  # the DEM's 2282-4211 m
    west, south, east, north = ds.lonlat_bounds
    assert -106 < west < east < -105 and 40 < south < north < 41  # Rocky Mountain National Park
    xmin, ymin, xmax, ymax = ds.bounds
    assert xmin < xmax and ymin < ymax


# A bad value of each kind: the keyword named first, the table's words after it (GET /v1/render's).
BAD = [
    (dict(fov=500), "fov: 500 is outside [0.1, 179] degrees"),
    (dict(pitch=90), "pitch: 90 is outside (-90, 90) degrees"),
    (dict(width=0), "width: 0 is outside [1,"),
    (dict(height=10.5), "height: 10.5 is not a whole number"),
    (dict(quality="ultra"), 'quality: "ultra" is not one of'),
    (dict(curvature="maybe"), 'curvature: "maybe" is not on or off'),
    (dict(alt_ref="sea"), 'alt_ref: "sea" is not msl or agl'),
    (dict(sky="red"), "sky: 'red' is not a colour RRGGBB"),
    (dict(alt="high"), "alt: 'high' is not a number"),
    (dict(tolerance=0), "tolerance: 0 is outside (0, 1000000] pixels"),
    (dict(heading=float("nan")), "heading: nan is not a finite number"),
    (dict(refraction=1), "refraction: 1 is outside [-1, 1)"),
    (dict(look_at_x=10), "look_at_y: is missing"),
    (dict(look_at_x=10, look_at_y=10, heading=3), "heading: a look-at point computes heading and pitch"),
    (dict(lat=40.3), "lat: give either --x/--y or --lat/--lon, not both"),
    (dict(width=16384, height=8193), "width: 16384x8193 is over the limit of"),  # max_pixels
]


@pytest.mark.parametrize("kwargs,message", BAD, ids=[next(iter(k)) + str(i) for i, (k, _) in enumerate(BAD)])
def test_bad_parameters_raise_value_error(ds, kwargs, message):
    with pytest.raises(ValueError) as e:
        ds.render(**{"x": 75, "y": 200, "alt": 5000, **kwargs})
    assert str(e.value).startswith(message.split(":")[0] + ": ") and message in str(e.value)


def test_bad_values_match_the_cli(ds, rmnp, voxel_binary, tmp_path):
    """The CLI refuses the same value, naming its flag, with the same words after the name."""
    import subprocess
    for key, value in [("fov", 500), ("pitch", 90), ("tolerance", 0)]:
        with pytest.raises(ValueError) as e:
            ds.render(**{key: value})
        run = subprocess.run([voxel_binary, "render", "--dataset", str(rmnp), "--out", str(tmp_path / "x.png"),
                              "--" + key, str(value)], capture_output=True, text=True)
        assert run.returncode == 2
        assert str(e.value).split(": ", 1)[1] in run.stderr


def test_lat_without_lon(ds):
    with pytest.raises(ValueError, match="^lon: is missing"):
        ds.render(lat=40.3, alt=5000)


def test_unknown_keyword_raises_type_error(ds):
    with pytest.raises(TypeError, match="'zoom'"):
        ds.render(zoom=2)


@pytest.mark.parametrize("keyword,value", [("label", "Peak@40.3,-105.6"), ("title", "RMNP"), ("north_arrow", True),
                                           ("scale_bar", True), ("font", "/x.ttf"), ("budget_ms", 5),
                                           ("jpeg_quality", 80)])
def test_a_cli_parameter_render_does_not_set_is_refused_not_dropped(ds, keyword, value):
    with pytest.raises(TypeError, match=f"does not take '{keyword}'"):
        ds.render(**{keyword: value})


def test_open_missing_dataset(tmp_path):
    with pytest.raises(ValueError, match="none: not a dataset folder"):
        voxel.open(str(tmp_path / "none"))


def test_two_threads_render_at_once(ds):
    """Both renders are inside the renderer at the same time (the GIL is released around it).

    Each render's start and end come from the C++ side (Image.stats, steady_clock, taken with the
    GIL released): were the GIL held, the second could not start before the first had finished.
    Attempts are repeated in case the scheduler runs them one after the other; no time bound.
    """
    camera = dict(x=75, y=200, alt=5000, pitch=-10, width=640, height=400, quality="high", threads=1)
    expected = np.asarray(ds.render(**camera)).copy()
    for attempt in range(10):
        barrier = threading.Barrier(2)
        images = [None, None]

        def work(i):
            barrier.wait()
            images[i] = ds.render(**camera)

        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        a, b = (img.stats for img in images)
        for img in images:
            assert np.array_equal(np.asarray(img), expected)  # concurrent renders give the same pixels
        if a["started"] < b["finished"] and b["started"] < a["finished"]:
            return
    pytest.fail(f"the renders never overlapped in 10 attempts (last: {a}, {b})")
