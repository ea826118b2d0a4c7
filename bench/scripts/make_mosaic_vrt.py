#!/usr/bin/env python3
"""Writes a VRT mosaic of one DEM repeated NX x NY times side by side (the big-mosaic benchmark's
input, docs/scale.md): usage make_mosaic_vrt.py DEM NX NY OUT.vrt. gdalbuildvrt places files by
their georeferencing, so one file at many places is written as SimpleSources here."""
import json
import subprocess
import sys
from xml.sax.saxutils import escape

dem, nx, ny, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
info = json.loads(subprocess.run(["gdalinfo", "-json", dem], check=True, capture_output=True, text=True).stdout)
w, h = info["size"]
gt = info["geoTransform"]
band = info["bands"][0]
lines = [f'<VRTDataset rasterXSize="{w * nx}" rasterYSize="{h * ny}">',
         f"  <SRS>{escape(info['coordinateSystem']['wkt'])}</SRS>",
         f"  <GeoTransform>{gt[0]!r}, {gt[1]!r}, 0, {gt[3]!r}, 0, {gt[5]!r}</GeoTransform>",
         '  <VRTRasterBand dataType="Float32" band="1">']
if "noDataValue" in band:
    lines.append(f"    <NoDataValue>{band['noDataValue']!r}</NoDataValue>")
for y in range(ny):
    for x in range(nx):
        lines.append(f'    <SimpleSource><SourceFilename relativeToVRT="0">{escape(dem)}</SourceFilename>'
                     f'<SourceBand>1</SourceBand><SrcRect xOff="0" yOff="0" xSize="{w}" ySize="{h}"/>'
                     f'<DstRect xOff="{x * w}" yOff="{y * h}" xSize="{w}" ySize="{h}"/></SimpleSource>')
lines += ["  </VRTRasterBand>", "</VRTDataset>"]
with open(out, "w") as f:
    f.write("\n".join(lines) + "\n")
print(f"{out}: {w * nx} x {h * ny} samples ({nx} x {ny} copies of {dem})")
