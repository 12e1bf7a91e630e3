// Little-endian reading and writing of the testbed's datagrams (a private header of the
// testbed layer): fixed-width integers and IEEE-754 binary64 by their bit patterns.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ncsmac::testbed::bytes {

template <typename T>
void put(std::vector<std::uint8_t>& out, T value) {
  static_assert(sizeof(T) <= 8);
  std::uint64_t bits = 0;
  if constexpr (std::is_same_v<T, double>) {
    bits = std::bit_cast<std::uint64_t>(value);
  } else {
    bits = static_cast<std::uint64_t>(value);
  }
  for (std::size_t k = 0; k < sizeof(T); ++k)
    out.push_back(static_cast<std::uint8_t>(bits >> (8 * k)));
}

// The T at `offset`; the caller has checked that sizeof(T) bytes are there.
template <typename T>
T get(std::span<const std::uint8_t> in, std::size_t offset) {
  std::uint64_t bits = 0;
  for (std::size_t k = 0; k < sizeof(T); ++k)
    bits |= static_cast<std::uint64_t>(in[offset + k]) << (8 * k);
  if constexpr (std::is_same_v<T, double>) {
    return std::bit_cast<double>(bits);
  } else {
    return static_cast<T>(bits);
  }
}

}  // namespace ncsmac::testbed::bytes
