#!/usr/bin/python3
"""Makes the sparse benchmark/test DEM of issue 10 from a real one: a DEM whose valid data is
about 7 % of the raster in survey swaths (the rest nodata), like bathymetry swath coverage.

  make_sparse_dem.py SRC.tif OUT.tif [WIDTH HEIGHT]     (default 2581 x 1998)

SRC is resampled (cubic) to WIDTH x HEIGHT Float32; a sample stays valid when it lies in one of
the diagonal, meandering swaths (period 200 samples, 14 samples wide => 7 % of the raster), minus
small dropouts inside the swaths (holes a few samples across, which a short fill distance closes);
everything else becomes nodata -9999. Deterministic (no random numbers), so runs compare.
Needs GDAL's Python bindings and numpy (Debian python3-gdal, pulled in by gdal-bin).
"""
import sys

import numpy as np
from osgeo import gdal

gdal.UseExceptions()


def main(argv):
    if len(argv) not in (3, 5):
        sys.exit(__doc__)
    src, out = argv[1], argv[2]
    w, h = (int(argv[3]), int(argv[4])) if len(argv) == 5 else (2581, 1998)
    mem = gdal.Translate("", src, format="MEM", width=w, height=h, resampleAlg="cubic", outputType=gdal.GDT_Float32)
    z = mem.GetRasterBand(1).ReadAsArray().astype(np.float32)
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    period, width = 200.0, 14.0
    u = (x * 0.8 + y * 0.6) + 40.0 * np.sin(y / 150.0)  # distance across the swaths, meandering
    valid = np.mod(u, period) < width
    dropout = (np.mod(x, 37) < 3) & (np.mod(y, 23) < 2)  # 3 x 2 holes inside the swaths
    valid &= ~dropout
    z[~valid] = -9999.0
    drv = gdal.GetDriverByName("GTiff")
    ds = drv.Create(out, w, h, 1, gdal.GDT_Float32, ["TILED=YES", "COMPRESS=DEFLATE", "PREDICTOR=3"])
    ds.SetGeoTransform(mem.GetGeoTransform())
    ds.SetProjection(mem.GetProjection())
    b = ds.GetRasterBand(1)
    b.SetNoDataValue(-9999.0)
    b.WriteArray(z)
    ds = None
    print(f"{out}: {w} x {h}, valid {valid.mean() * 100:.2f} %, nodata {100 - valid.mean() * 100:.2f} %")


if __name__ == "__main__":
    main(sys.argv)
