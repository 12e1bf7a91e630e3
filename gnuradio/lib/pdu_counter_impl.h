// The pdu_counter block (include/gnuradio/ncsmac/pdu_counter.h).
#pragma once

#include <gnuradio/ncsmac/pdu_counter.h>

#include <atomic>
#include <deque>

namespace gr::ncsmac {

class pdu_counter_impl : public pdu_counter {
 public:
  explicit pdu_counter_impl(const std::vector<std::string>& ports);
  std::uint64_t count(const std::string& port) const override;

 private:
  std::vector<std::string> ports_;
  std::deque<std::atomic<std::uint64_t>> counts_;  // one per port, in order (not movable)
};

}  // namespace gr::ncsmac
