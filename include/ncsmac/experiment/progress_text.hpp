// What a long run prints about its progress: a bar with the count and the estimated time
// left on a terminal, a plain line elsewhere. Pure (time comes in as an argument) so that it
// can be tested; apps/ncsmac decides when to print.
#pragma once

#include <cstddef>
#include <string>

namespace ncsmac::experiment {

// e.g. "[##########··········]  50 %  560/1120 repetitions  12 s elapsed, ETA 12 s".
// ETA is the elapsed time scaled by what is left (unknown before the first finished task).
std::string progress_text(std::size_t finished, std::size_t total, double elapsed_s, bool bar);

// "42 s", "3 min 05 s", "1 h 02 min".
std::string duration_text(double seconds);

}  // namespace ncsmac::experiment
