// Sorts the datagrams between two processes by the sequence numbers their sender puts in
// every datagram (app protocol and air envelope), per sender key:
//   - in order or ahead: fresh; the numbers skipped are counted lost (for now);
//   - below the highest seen, within the last 64, not seen before: reordered (one of the
//     numbers counted lost came after all);
//   - one seen before: a duplicate;
//   - 0 after others, or more than 64 below the highest: the sender restarted (every sender
//     starts at 0), and counting starts over from it (a duplicate of a sender's first datagram
//     is taken for a restart too).
// A receiver uses fresh and restart datagrams and drops reordered and duplicated ones: a late
// sample, update, input or frame is stale in real time, and a duplicate would be taken twice.
// UDP on loopback rarely loses or reorders, so a non-zero count says a receiver's buffer
// overflowed (the process could not keep up) or a sender misbehaves.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>

namespace ncsmac::testbed {

enum class SequenceVerdict { fresh, reordered, duplicate, restart };

class SequenceGaps {
 public:
  static constexpr std::uint32_t window = 64;

  SequenceVerdict observe(std::uint64_t sender_key, std::uint32_t sequence);
  // Whether a datagram with this verdict is used.
  static bool use(SequenceVerdict verdict) {
    return verdict == SequenceVerdict::fresh || verdict == SequenceVerdict::restart;
  }

  std::uint64_t lost() const { return lost_; }
  std::uint64_t reordered() const { return reordered_; }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t restarts() const { return restarts_; }
  // The four counts into a process report: datagrams_lost, datagrams_reordered,
  // datagrams_duplicated, sender_restarts.
  void count_into(std::map<std::string, std::uint64_t>& counters) const;

 private:
  struct Sender {
    std::uint32_t next = 0;  // one past the highest seen
    std::uint64_t seen = 0;  // bit k: next - 1 - k was seen
  };
  std::unordered_map<std::uint64_t, Sender> senders_;
  std::uint64_t lost_ = 0;
  std::uint64_t reordered_ = 0;
  std::uint64_t duplicates_ = 0;
  std::uint64_t restarts_ = 0;
};

}  // namespace ncsmac::testbed
