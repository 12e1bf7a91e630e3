#include "pdu_counter_impl.h"

#include <gnuradio/io_signature.h>

#include <algorithm>
#include <stdexcept>

namespace gr::ncsmac {

pdu_counter::sptr pdu_counter::make(const std::vector<std::string>& ports) {
  return gnuradio::make_block_sptr<pdu_counter_impl>(ports);
}

pdu_counter_impl::pdu_counter_impl(const std::vector<std::string>& ports)
    : gr::block("ncsmac_pdu_counter", gr::io_signature::make(0, 0, 0),
                gr::io_signature::make(0, 0, 0)),
      ports_(ports) {
  if (ports.empty()) throw std::invalid_argument("ports: none; allowed: one name or more");
  for (std::size_t k = 0; k < ports.size(); ++k) {
    if (ports[k].empty() || ports[k] == "system" ||
        std::count(ports.begin(), ports.end(), ports[k]) > 1)
      throw std::invalid_argument("ports: '" + ports[k] +
                                  "'; allowed: distinct names other than 'system'");
    counts_.emplace_back(0);
    std::atomic<std::uint64_t>& counter = counts_.back();
    message_port_register_in(pmt::mp(ports[k]));
    set_msg_handler(pmt::mp(ports[k]), [&counter](const pmt::pmt_t&) {
      counter.fetch_add(1, std::memory_order_relaxed);
    });
  }
}

std::uint64_t pdu_counter_impl::count(const std::string& port) const {
  const auto it = std::find(ports_.begin(), ports_.end(), port);
  if (it == ports_.end()) throw std::invalid_argument("count: no port '" + port + "'");
  return counts_[static_cast<std::size_t>(it - ports_.begin())].load(std::memory_order_relaxed);
}

}  // namespace gr::ncsmac
