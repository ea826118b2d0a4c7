#pragma once
// "Did you mean": the nearest subcommand or flag to a mistyped one, for usage errors.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace voxel::cli {

// The candidate nearest to `word` by edit distance, when it is near enough to be a typo (at most
// 2 edits, and fewer than half the word's letters); nullopt otherwise.
std::optional<std::string> nearest_word(const std::string& word, const std::vector<std::string>& candidates);

// A hint for the command line `app` refused: "did you mean render?" for an unknown subcommand,
// "did you mean --dataset?" for an unknown flag of the subcommand given; nullopt when none fits.
std::optional<std::string> usage_suggestion(CLI::App& app, int argc, char** argv);

}  // namespace voxel::cli
