#include "ncsmac/testbed/sequence_gaps.hpp"

namespace ncsmac::testbed {

bool SequenceGaps::observe(std::uint64_t sender_key, std::uint32_t sequence) {
  const auto [it, first] = next_.try_emplace(sender_key, 0);
  std::uint32_t& next = it->second;
  if (!first && sequence < next) {
    ++late_;
    return false;
  }
  // A first datagram from a sender counts the ones before it as lost too: senders start at 0.
  lost_ += sequence - next;
  next = sequence + 1;
  return true;
}

}  // namespace ncsmac::testbed
