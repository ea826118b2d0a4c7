#pragma once
// What every `voxel` subcommand shares about talking to people and scripts (README, "Exit codes"):
// -q/--quiet and -v/--verbose, progress as a bar on a terminal or JSON lines (--progress json),
// and the exit codes 0 ok, 1 failure at run time, 2 bad usage or input.
#include <chrono>
#include <string>

#include <CLI/CLI.hpp>

namespace voxel::cli {

inline constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;

// -1 quiet (errors only), 0 normal, 1 verbose. Set by the flags of whichever subcommand runs.
int verbosity();
bool quiet();
bool verbose();
// Adds -q/--quiet and -v/--verbose to a subcommand.
void add_verbosity_flags(CLI::App& cmd);

enum class ProgressMode { automatic, bar, json, none };
// Adds --progress auto|bar|json|none (default auto: a bar when stderr is a terminal, else nothing).
void add_progress_option(CLI::App& cmd, std::string& mode);
ProgressMode progress_mode(const std::string& mode);

// Frame or step progress on stderr: a one-line bar, or one JSON object per update.
class Progress {
 public:
  explicit Progress(ProgressMode mode);
  bool active() const { return mode_ != ProgressMode::none; }
  // Items done of total (kept: done without work, e.g. frames resumed).
  void update(int done, int total, int kept = 0);
  // A fraction in [0, 1] of a named stage (ingest).
  void stage(double fraction, const std::string& stage);
  void finish();

 private:
  ProgressMode mode_;  // resolved: bar, json or none
  std::chrono::steady_clock::time_point start_;
  bool drawn_ = false;
};

}  // namespace voxel::cli
