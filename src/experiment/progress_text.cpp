#include "ncsmac/experiment/progress_text.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace ncsmac::experiment {

std::string duration_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

std::string progress_text(std::size_t finished, std::size_t total, double elapsed_s, bool bar) {
  const double fraction = total == 0 ? 1.0 : static_cast<double>(finished) / static_cast<double>(total);
  std::string eta = "ETA ?";
  if (finished > 0) {
    eta = finished >= total ? "done"
                            : "ETA " + duration_text(elapsed_s * static_cast<double>(total - finished) /
                                                     static_cast<double>(finished));
  }
  const std::string counts = fmt::format("{:3.0f} %  {}/{} repetitions  {} elapsed, {}",
                                         std::floor(fraction * 100.0), finished, total,
                                         duration_text(elapsed_s), eta);
  if (!bar) return "progress: " + counts;
  constexpr int kWidth = 20;
  const int filled = static_cast<int>(std::floor(fraction * kWidth));
  std::string drawn = "[";
  for (int i = 0; i < kWidth; ++i) drawn += i < filled ? "#" : "-";
  return drawn + "] " + counts;
}

}  // namespace ncsmac::experiment
