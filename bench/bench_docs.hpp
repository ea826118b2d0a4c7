#pragma once
// The generated block of docs/accuracy.md: markdown tables made from results.json, written between
// the markers <!-- bench:begin --> and <!-- bench:end -->; the plot is copied to docs/trade.png.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace voxel::bench {

std::string results_markdown(const nlohmann::json& results);

// The curve point (a view's "curve" in results.json) with the lowest MAE among those at most as
// slow as `ms`; null when every point is slower.
const nlohmann::json* best_curve_point_within(const nlohmann::json& curve, double ms);

// Replaces the block between the markers (Error naming the file when they are missing) and copies
// <out>/trade.png to docs/trade.png.
void update_docs(const std::filesystem::path& source_root, const std::filesystem::path& out,
                 const nlohmann::json& results);

}  // namespace voxel::bench
