// Counts datagrams lost between two processes from the sequence numbers their sender puts in
// every datagram (app protocol and air envelope): per sender key, a sequence number that
// skips ahead counts the skipped ones as lost; one that comes late (below the highest seen)
// was reordered, and one seen again is a duplicate. UDP on loopback rarely loses, so a
// non-zero count says a receiver's buffer overflowed: the process could not keep up.
#pragma once

#include <cstdint>
#include <unordered_map>

namespace ncsmac::testbed {

class SequenceGaps {
 public:
  // Returns false for a duplicate or reordered datagram (the receiver may still use it).
  bool observe(std::uint64_t sender_key, std::uint32_t sequence);

  std::uint64_t lost() const { return lost_; }
  std::uint64_t late() const { return late_; }  // reordered or duplicated

 private:
  std::unordered_map<std::uint64_t, std::uint32_t> next_;  // expected next sequence
  std::uint64_t lost_ = 0;
  std::uint64_t late_ = 0;
};

}  // namespace ncsmac::testbed
