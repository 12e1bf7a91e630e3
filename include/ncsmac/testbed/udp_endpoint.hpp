// One process's UDP socket (standalone Asio), bound to one address and port, loopback by
// default: it hands every datagram it receives to a handler and sends datagrams to a port on
// the same address. A datagram larger than the receive buffer is cut by the kernel and then
// fails to decode, which the receiver counts.
#pragma once

#include <array>
#include <asio/io_context.hpp>
#include <asio/ip/udp.hpp>
#include <cstdint>
#include <functional>
#include <span>
#include <string>

namespace ncsmac::testbed {

class UdpEndpoint {
 public:
  using Handler = std::function<void(std::span<const std::uint8_t> datagram)>;

  // Binds address:port (std::system_error naming both when it cannot) and starts receiving.
  UdpEndpoint(asio::io_context& io, const asio::ip::address& address, std::uint16_t port,
              Handler handler);

  void send(std::uint16_t port, std::span<const std::uint8_t> datagram);

  std::uint64_t send_failures() const { return send_failures_; }
  std::uint64_t receive_errors() const { return receive_errors_; }

 private:
  void receive();

  asio::ip::address address_;
  asio::ip::udp::socket socket_;
  asio::ip::udp::endpoint sender_;
  Handler handler_;
  std::array<std::uint8_t, 65536> buffer_{};
  std::uint64_t send_failures_ = 0;
  std::uint64_t receive_errors_ = 0;
};

// 127.0.0.1 unless `text` names another address (which must be asked for explicitly);
// std::invalid_argument naming the text when it is no IP address.
asio::ip::address endpoint_address(const std::string& text);

}  // namespace ncsmac::testbed
