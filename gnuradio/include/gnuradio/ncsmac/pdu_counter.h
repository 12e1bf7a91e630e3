// pdu_counter: counts the messages on each of its input message ports (named at make) and
// drops them; count(port) reads a count from any thread. phy_rx counts its headers, passed
// and failed frames with it (a message handler in C++: no Python call per frame).
#pragma once

#include <gnuradio/block.h>
#include <gnuradio/ncsmac/api.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gr::ncsmac {

class NCSMAC_API pdu_counter : virtual public gr::block {
 public:
  using sptr = std::shared_ptr<pdu_counter>;

  // ports: the input ports' names, at least one, each once (std::invalid_argument otherwise).
  static sptr make(const std::vector<std::string>& ports);

  // Messages that reached `port` so far (std::invalid_argument for a port it does not have).
  virtual std::uint64_t count(const std::string& port) const = 0;
};

}  // namespace gr::ncsmac
