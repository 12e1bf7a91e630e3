// Discrete time of a control loop: the index t of a sampling period (paper: x[t], Δ[t]).
#pragma once

#include <cstdint>

namespace ncsmac {

using Step = std::int64_t;

}  // namespace ncsmac
