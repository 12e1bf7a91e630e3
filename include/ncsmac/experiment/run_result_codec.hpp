// A sim::RunResult as bytes and back, for sending a repetition's result between the
// processes of a distributed run (docs/mpi.md). Every field is copied bit for bit (doubles as
// their IEEE-754 bytes, NaN payloads and signed zeros included), so a result decoded in the
// process that writes the store is the result simulated elsewhere. Both ends must be the
// same build on machines of the same byte order; the encoding starts with a marker that
// decode checks.
#pragma once

#include <string>
#include <string_view>

#include "ncsmac/sim/run_result.hpp"

namespace ncsmac::experiment {

std::string encode_run_result(const sim::RunResult& result);

// std::runtime_error when `bytes` is not an encoding of this build (another byte order, cut
// short or with bytes left over).
sim::RunResult decode_run_result(std::string_view bytes);

}  // namespace ncsmac::experiment
