#include "progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace voxel::flyover {

ProgressBar::ProgressBar() : active_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(int done, int total, int kept) {
  if (!active_ || total <= 0) return;
  constexpr int kWidth = 30;
  const int filled = int(double(done) / total * kWidth);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int rendered = done - kept;
  const double fps = s > 0 ? rendered / s : 0;
  const double eta = fps > 0 ? (total - done) / fps : 0;
  std::fprintf(stderr, "\r[%s%s] %d/%d frames  %.1f fps  kept %d  eta %.0f s ",
               std::string(std::size_t(filled), '#').c_str(), std::string(std::size_t(kWidth - filled), ' ').c_str(),
               done, total, fps, kept, eta);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (active_) std::fputc('\n', stderr);
}

}  // namespace voxel::flyover
