#pragma once
// trade.png: time per frame (x, log) against mean absolute error to `reference` (y), one panel per
// scene view, knob sweeps as lines, the Pareto front dashed, presets labelled. Drawn by gnuplot
// (Debian gnuplot-nox) from data files written beside the plot (<out>/plot/).
#include <filesystem>

#include <nlohmann/json.hpp>

namespace voxel::bench {

// Writes <out>/plot/*.dat and trade.gp and runs gnuplot to make <out>/trade.png; throws Error
// naming gnuplot when it is missing or fails.
void write_trade_plot(const nlohmann::json& trade, const std::filesystem::path& out);

}  // namespace voxel::bench
