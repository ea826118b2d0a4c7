#include "dataset_output.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <vector>

#include "ingest_trace.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/core/thread_pool.hpp"
#include "voxel/core/xml_text.hpp"

namespace voxel::ingest_detail {

namespace {

// Tile path relative to the dataset folder, as the renderer names it.
std::string relative_tile(int level, int tx, int ty, bool color) {
  std::string p = tile_path(".", level, tx, ty, color);
  if (p.rfind("./", 0) == 0) p = p.substr(2);
  return p;
}

}  // namespace

int levels_for(int width, int height, int tile_size) {
  int k = 0;
  while ((((std::int64_t(width) + (std::int64_t(1) << k) - 1) >> k) > tile_size) ||
         (((std::int64_t(height) + (std::int64_t(1) << k) - 1) >> k) > tile_size))
    ++k;
  return k + 1;
}

int write_tile_row(DatasetWriter& writer, int level, int tile_size, int ty, const Raster<float>& z,
                   const RgbRaster& rgb, const Quantizer& q, double& max_error_m) {
  const int tiles = (z.width + tile_size - 1) / tile_size;
  // PNG encoding dominates ingest time, so the tiles are cut and written as tasks of core's pool;
  // each task writes one whole tile (distinct files), and DatasetWriter::write_tile touches no
  // shared state beyond creating the (same) level folders, which tolerates concurrent creation.
  std::vector<double> worst(std::size_t(tiles), 0.0);  // per tile: the maximum is order-free
  std::atomic<bool> failed{false};
  auto write_one = [&](int tx) {
    if (failed) return;  // a tile failed: leave the rest
    std::optional<TraceSpan> span(std::in_place, "cut tile", level);
    const int x0 = tx * tile_size, y0 = 0;  // z and rgb hold exactly this tile row
    const int w = std::min(tile_size, z.width - x0), h = std::min(tile_size, z.height - y0);
    GreyImage heights;
    heights.width = w;
    heights.height = h;
    heights.bits = q.bits;
    heights.value.resize(std::size_t(w) * h);
    Image colors(w, h);
    double tile_worst = 0;
    for (int r = 0; r < h; ++r) {
      const float* zr = &z.at(x0, y0 + r);
      std::uint16_t* codes = heights.value.data() + std::size_t(r) * w;
      for (int c = 0; c < w; ++c) {
        const double m = zr[c];
        const std::uint16_t code = q.code(m);
        codes[c] = code;
        if (!std::isnan(m)) tile_worst = std::max(tile_worst, std::abs(q.metres(code) - m));
      }
      std::memcpy(colors.pixel(0, r), rgb.px(x0, y0 + r), std::size_t(w) * 3);
    }
    worst[std::size_t(tx)] = tile_worst;
    span.emplace("write tile", level);
    try {
      writer.write_tile(level, tx, ty, heights, colors);
    } catch (...) {
      failed = true;
      throw;  // parallel_for rethrows the lowest tile's error
    }
  };
  // At most 8 tiles at once, ingest's cap before the shared pool (the bytes do not depend on it).
  parallel_for(tiles, std::min(tiles, 8), write_one);
  for (double e : worst) max_error_m = std::max(max_error_m, e);
  return tiles;
}

std::string level0_vrt(const Manifest& m, const Grid& grid, bool color) {
  std::ostringstream x;
  x << "<VRTDataset rasterXSize=\"" << m.width << "\" rasterYSize=\"" << m.height << "\">\n";
  if (!grid.wkt.empty()) x << "  <SRS dataAxisToSRSAxisMapping=\"1,2\">" << xml_escaped(grid.wkt) << "</SRS>\n";
  x << "  <GeoTransform>";
  for (int k = 0; k < 6; ++k) x << (k ? ", " : "") << number_text(grid.gt[k]);
  x << "</GeoTransform>\n";
  const int tx_n = (m.width + m.tile_size - 1) / m.tile_size, ty_n = (m.height + m.tile_size - 1) / m.tile_size;
  const int bands = color ? 3 : 1;
  static const char* interp[] = {"Red", "Green", "Blue"};
  for (int b = 1; b <= bands; ++b) {
    x << "  <VRTRasterBand dataType=\"" << (color || m.bits == 8 ? "Byte" : "UInt16") << "\" band=\"" << b << "\">\n";
    if (color) {
      x << "    <ColorInterp>" << interp[b - 1] << "</ColorInterp>\n";
    } else {
      x << "    <Description>elevation code; metres = Offset + Scale * code</Description>\n";
      x << "    <Offset>" << number_text(m.offset) << "</Offset>\n    <Scale>" << number_text(m.scale) << "</Scale>\n";
      x << "    <UnitType>m</UnitType>\n";
      if (m.nodata_code) x << "    <NoDataValue>" << *m.nodata_code << "</NoDataValue>\n";
    }
    for (int ty = 0; ty < ty_n; ++ty) {
      for (int tx = 0; tx < tx_n; ++tx) {
        const int w = std::min(m.tile_size, m.width - tx * m.tile_size);
        const int h = std::min(m.tile_size, m.height - ty * m.tile_size);
        x << "    <SimpleSource>\n      <SourceFilename relativeToVRT=\"1\">"
          << xml_escaped(relative_tile(0, tx, ty, color)) << "</SourceFilename>\n"
          << "      <SourceBand>" << b << "</SourceBand>\n"
          << "      <SrcRect xOff=\"0\" yOff=\"0\" xSize=\"" << w << "\" ySize=\"" << h << "\"/>\n"
          << "      <DstRect xOff=\"" << tx * m.tile_size << "\" yOff=\"" << ty * m.tile_size << "\" xSize=\"" << w
          << "\" ySize=\"" << h << "\"/>\n    </SimpleSource>\n";
      }
    }
    x << "  </VRTRasterBand>\n";
  }
  x << "</VRTDataset>\n";
  return x.str();
}

}  // namespace voxel::ingest_detail
