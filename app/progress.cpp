#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

namespace voxel::cli {

namespace {
int g_verbosity = 0;
}

int verbosity() { return g_verbosity; }
bool quiet() { return g_verbosity < 0; }
bool verbose() { return g_verbosity > 0; }

void add_verbosity_flags(CLI::App& cmd) {
  cmd.add_flag_callback(
      "-q,--quiet", [] { g_verbosity = -1; }, "print nothing but errors");
  cmd.add_flag_callback(
      "-v,--verbose", [] { g_verbosity = 1; }, "print more about what is done");
}

void add_progress_option(CLI::App& cmd, std::string& mode) {
  mode = "auto";
  cmd.add_option("--progress", mode, "progress on stderr: auto (a bar on a terminal), bar, json (one line each), none")
      ->check(CLI::IsMember({"auto", "bar", "json", "none"}))
      ->capture_default_str();
}

ProgressMode progress_mode(const std::string& mode) {
  if (mode == "bar") return ProgressMode::bar;
  if (mode == "json") return ProgressMode::json;
  if (mode == "none") return ProgressMode::none;
  return ProgressMode::automatic;
}

Progress::Progress(ProgressMode mode) : mode_(mode), start_(std::chrono::steady_clock::now()) {
  if (mode_ == ProgressMode::automatic) mode_ = isatty(STDERR_FILENO) == 1 ? ProgressMode::bar : ProgressMode::none;
  if (quiet() && mode_ == ProgressMode::bar) mode_ = ProgressMode::none;  // -q: errors only (json was asked for)
}

void Progress::update(int done, int total, int kept) {
  if (mode_ == ProgressMode::none || total <= 0) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int worked = done - kept;
  const double rate = s > 0 ? worked / s : 0;
  const double eta = rate > 0 ? (total - done) / rate : 0;
  if (mode_ == ProgressMode::json) {
    std::fprintf(stderr, "%s\n",
                 nlohmann::json{{"event", "progress"},
                                {"done", done},
                                {"total", total},
                                {"kept", kept},
                                {"fps", std::round(rate * 100) / 100},
                                {"eta_s", std::round(eta * 10) / 10}}
                     .dump()
                     .c_str());
  } else {
    constexpr int kWidth = 30;
    const int filled = int(double(done) / total * kWidth);
    std::fprintf(stderr, "\r[%s%s] %d/%d frames  %.1f fps  kept %d  eta %.0f s ",
                 std::string(std::size_t(filled), '#').c_str(), std::string(std::size_t(kWidth - filled), ' ').c_str(),
                 done, total, rate, kept, eta);
    drawn_ = true;
  }
  std::fflush(stderr);
}

void Progress::stage(double fraction, const std::string& stage) {
  if (mode_ == ProgressMode::none) return;
  if (mode_ == ProgressMode::json) {
    std::fprintf(
        stderr, "%s\n",
        nlohmann::json{{"event", "progress"}, {"stage", stage}, {"fraction", std::round(fraction * 1000) / 1000}}
            .dump()
            .c_str());
  } else {
    const int width = 30, filled = int(fraction * width + 0.5);
    std::fprintf(stderr, "\r[%-*.*s] %3d%% %-12s", width, filled, "##############################",
                 int(fraction * 100 + 0.5), stage.c_str());
    drawn_ = true;
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

}  // namespace voxel::cli
