#include "ncsmac/testbed/udp_endpoint.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <stdexcept>
#include <system_error>

namespace ncsmac::testbed {

UdpEndpoint::UdpEndpoint(asio::io_context& io, const asio::ip::address& address, std::uint16_t port,
                         Handler handler)
    : address_(address), socket_(io), handler_(std::move(handler)) {
  const asio::ip::udp::endpoint local(address, port);
  std::error_code error;
  socket_.open(local.protocol(), error);
  if (!error) socket_.bind(local, error);
  if (error) {
    throw std::system_error(error,
                            fmt::format("UDP {}:{}: cannot bind", address.to_string(), port));
  }
  // Room for a burst of datagrams while the process is busy (a beacon heard by N nodes).
  std::error_code ignored;
  socket_.set_option(asio::socket_base::receive_buffer_size(1 << 20), ignored);
  receive();
}

void UdpEndpoint::send(std::uint16_t port, std::span<const std::uint8_t> datagram) {
  std::error_code error;
  socket_.send_to(asio::buffer(datagram.data(), datagram.size()),
                  asio::ip::udp::endpoint(address_, port), 0, error);
  if (error) {
    ++send_failures_;
    spdlog::debug("UDP send to port {} failed: {}", port, error.message());
  }
}

void UdpEndpoint::receive() {
  socket_.async_receive_from(asio::buffer(buffer_), sender_,
                             [this](std::error_code error, std::size_t size) {
                               if (error == asio::error::operation_aborted) return;
                               if (error) {
                                 // On Linux an ICMP "port unreachable" for an earlier send shows up
                                 // here; not fatal.
                                 ++receive_errors_;
                               } else {
                                 handler_(std::span<const std::uint8_t>(buffer_.data(), size));
                               }
                               receive();
                             });
}

asio::ip::address endpoint_address(const std::string& text) {
  if (text.empty()) return asio::ip::address_v4::loopback();
  std::error_code error;
  const asio::ip::address address = asio::ip::make_address(text, error);
  if (error) throw std::invalid_argument(fmt::format("--address {}: not an IP address", text));
  return address;
}

}  // namespace ncsmac::testbed
