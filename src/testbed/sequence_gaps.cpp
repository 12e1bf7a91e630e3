#include "ncsmac/testbed/sequence_gaps.hpp"

namespace ncsmac::testbed {

SequenceVerdict SequenceGaps::observe(std::uint64_t sender_key, std::uint32_t sequence) {
  const auto [it, first] = senders_.try_emplace(sender_key);
  Sender& sender = it->second;
  SequenceVerdict verdict = SequenceVerdict::fresh;
  if (!first && sequence < sender.next) {
    const std::uint32_t behind = sender.next - 1 - sequence;
    if (sequence != 0 && behind < window) {
      const std::uint64_t bit = std::uint64_t{1} << behind;
      if ((sender.seen & bit) != 0) {
        ++duplicates_;
        return SequenceVerdict::duplicate;
      }
      sender.seen |= bit;
      ++reordered_;
      if (lost_ > 0) --lost_;  // counted lost when it was skipped
      return SequenceVerdict::reordered;
    }
    ++restarts_;
    sender = Sender{};
    verdict = SequenceVerdict::restart;
  }
  // A first datagram counts the ones before it as lost too: senders start at 0.
  const std::uint32_t skipped = sequence - sender.next;
  lost_ += skipped;
  sender.seen = skipped + 1 >= 64 ? 0 : sender.seen << (skipped + 1);
  sender.seen |= 1;
  sender.next = sequence + 1;
  return verdict;
}

void SequenceGaps::count_into(std::map<std::string, std::uint64_t>& counters) const {
  counters["datagrams_lost"] = lost_;
  counters["datagrams_reordered"] = reordered_;
  counters["datagrams_duplicated"] = duplicates_;
  counters["sender_restarts"] = restarts_;
}

}  // namespace ncsmac::testbed
