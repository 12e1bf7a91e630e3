#include "ncsmac/mac/round_robin_policy.hpp"

namespace ncsmac::mac {

LoopId RoundRobinPolicy::select([[maybe_unused]] TimeNs now, std::uint64_t grant,
                                std::span<const LoopView> loops) {
  if (loops.empty()) return no_loop;
  return loops[grant % loops.size()].loop;
}

}  // namespace ncsmac::mac
