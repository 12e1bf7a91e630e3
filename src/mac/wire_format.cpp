#include "ncsmac/mac/wire_format.hpp"

#include <fmt/format.h>

#include <bit>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "ncsmac/mac/crc16.hpp"

namespace ncsmac::mac {

namespace {

// Payload sizes of version 1 (docs/wire-format.md, one table per frame type).
constexpr std::size_t beacon_fixed_bytes = 16;  // frame length, slot duration, slot index, count
constexpr std::size_t schedule_entry_bytes = 2;
constexpr std::size_t poll_bytes = 2;
constexpr std::size_t data_fixed_bytes = 15;  // loop id, update sequence, ν, count
constexpr std::size_t state_entry_bytes = 8;
constexpr std::size_t ack_bytes = 14;

std::size_t payload_size(const Beacon& beacon) {
  return beacon_fixed_bytes + schedule_entry_bytes * beacon.schedule.size();
}
std::size_t payload_size(const Poll&) {
  return poll_bytes;
}
std::size_t payload_size(const Data& data) {
  return data_fixed_bytes + state_entry_bytes * data.state.size();
}
std::size_t payload_size(const Ack&) {
  return ack_bytes;
}

std::size_t payload_size(const Payload& payload) {
  return std::visit([](const auto& p) { return payload_size(p); }, payload);
}

void require_valid(const Frame& frame) {
  if (auto problem = frame_problem(frame)) {
    throw std::invalid_argument("mac::encode: " + *problem);
  }
  if (auto problem = wire_problem(frame)) {
    throw std::invalid_argument("mac::encode: " + *problem);
  }
}

std::optional<std::string> wire_loop_problem(const char* field, LoopId id) {
  if (id <= wire_max_loop_id) return std::nullopt;
  return fmt::format("{} is {}, the wire format carries loop ids up to {}", field, id,
                     wire_max_loop_id);
}

std::optional<std::string> wire_payload_problem(const Beacon& beacon) {
  for (std::size_t slot = 0; slot < beacon.schedule.size(); ++slot) {
    if (beacon.schedule[slot] > wire_max_loop_id) {
      return wire_loop_problem(fmt::format("beacon.schedule[{}]", slot).c_str(),
                               beacon.schedule[slot]);
    }
  }
  return std::nullopt;
}
std::optional<std::string> wire_payload_problem(const Poll& poll) {
  return wire_loop_problem("poll.loop_id", poll.loop_id);
}
std::optional<std::string> wire_payload_problem(const Data& data) {
  return wire_loop_problem("data.loop_id", data.loop_id);
}
std::optional<std::string> wire_payload_problem(const Ack& ack) {
  return wire_loop_problem("ack.loop_id", ack.loop_id);
}

std::optional<std::string> wire_address_problem(const char* field, NodeAddress address) {
  if (address == broadcast_address || address <= wire_max_loop_id) return std::nullopt;
  return fmt::format("{} is {}, the wire format carries addresses up to {} and the broadcast "
                     "address",
                     field, address, wire_max_loop_id);
}

// An address's 16 bits on the air and back (the broadcast address is all ones in both).
std::uint16_t wire_address(NodeAddress address) {
  return address == broadcast_address ? wire_broadcast_address
                                      : static_cast<std::uint16_t>(address);
}
NodeAddress memory_address(std::uint16_t bits) {
  return bits == wire_broadcast_address ? broadcast_address : NodeAddress{bits};
}

// Appends little-endian values.
class ByteWriter {
 public:
  explicit ByteWriter(std::size_t capacity_bytes) { bytes_.reserve(capacity_bytes); }

  void u8(std::uint8_t value) { bytes_.push_back(value); }
  void u16(std::uint16_t value) { put(value, 2); }
  void u32(std::uint32_t value) { put(value, 4); }
  void u64(std::uint64_t value) { put(value, 8); }
  void i64(std::int64_t value) { put(static_cast<std::uint64_t>(value), 8); }  // two's complement
  void f64(double value) { put(std::bit_cast<std::uint64_t>(value), 8); }      // IEEE-754 bits

  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  void put(std::uint64_t value, int size_bytes) {
    for (int i = 0; i < size_bytes; ++i) {
      bytes_.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
    }
  }

  std::vector<std::uint8_t> bytes_;
};

// Reads little-endian values from a span. A read past the end yields 0 and sets failed(); the
// decoder checks lengths before it reads, so failed() is a second line of defence.
class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  std::int64_t i64() { return static_cast<std::int64_t>(get(8)); }  // two's complement
  double f64() { return std::bit_cast<double>(get(8)); }

  bool failed() const { return failed_; }

 private:
  std::uint64_t get(std::size_t size_bytes) {
    if (bytes_.size() - position_ < size_bytes) {
      failed_ = true;
      position_ = bytes_.size();
      return 0;
    }
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < size_bytes; ++i) {
      value |= static_cast<std::uint64_t>(bytes_[position_ + i]) << (8 * i);
    }
    position_ += size_bytes;
    return value;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t position_ = 0;
  bool failed_ = false;
};

void write_payload(ByteWriter& out, const Beacon& beacon) {
  out.u16(beacon.frame_length_slots);
  out.u32(beacon.slot_duration_us);
  out.u64(beacon.slot_index);
  out.u16(static_cast<std::uint16_t>(beacon.schedule.size()));  // ≤ 1024 (validated)
  for (const LoopId loop : beacon.schedule) {
    out.u16(static_cast<std::uint16_t>(loop));  // ≤ wire_max_loop_id (validated)
  }
}

void write_payload(ByteWriter& out, const Poll& poll) {
  out.u16(static_cast<std::uint16_t>(poll.loop_id));
}

void write_payload(ByteWriter& out, const Data& data) {
  out.u16(static_cast<std::uint16_t>(data.loop_id));
  out.u32(data.update_sequence);
  out.i64(data.generation_step);
  out.u8(static_cast<std::uint8_t>(data.state.size()));  // ≤ 16 (validated)
  for (const double x : data.state) {
    out.f64(x);
  }
}

void write_payload(ByteWriter& out, const Ack& ack) {
  out.u16(static_cast<std::uint16_t>(ack.loop_id));
  out.u32(ack.acked_update_sequence);
  out.i64(ack.generation_step);
}

DecodeError error(DecodeErrorCode code, std::string message) {
  return DecodeError{code, std::move(message)};
}

DecodeError length_error(std::string_view type, std::size_t payload_bytes, std::size_t needed_bytes,
                         std::string_view what) {
  return error(DecodeErrorCode::bad_length, fmt::format("{} payload has {} bytes, {} needs {}",
                                                        type, payload_bytes, what, needed_bytes));
}

// Each read_payload gets exactly the payload bytes the header announced (the length is
// checked against the buffer already), checks them against the type's layout and fills the
// payload, which read_payload_as constructs in place in the frame: moving a std::variant here
// trips GCC 12's -Wmaybe-uninitialized under -fsanitize=address. A count past the inline
// capacity of the schedule or state is a bad field, found before anything is stored; the
// other limits are frame_problem's, checked on the whole frame.
std::optional<DecodeError> read_payload(std::span<const std::uint8_t> payload, Beacon& beacon) {
  if (payload.size() < beacon_fixed_bytes) {
    return length_error("beacon", payload.size(), beacon_fixed_bytes, "the fixed part");
  }
  ByteReader in(payload);
  beacon.frame_length_slots = in.u16();
  beacon.slot_duration_us = in.u32();
  beacon.slot_index = in.u64();
  const std::size_t entries = in.u16();
  const std::size_t needed = beacon_fixed_bytes + schedule_entry_bytes * entries;
  if (payload.size() != needed) {
    return length_error("beacon", payload.size(), needed,
                        fmt::format("a schedule of {} entries", entries));
  }
  if (entries > Schedule::capacity()) {
    return error(DecodeErrorCode::bad_field,
                 fmt::format("beacon.schedule has {} entries, more than the {} slots of the "
                             "longest frame",
                             entries, max_frame_length_slots));
  }
  beacon.schedule.resize(entries);
  for (LoopId& loop : beacon.schedule) {
    loop = in.u16();
  }
  return std::nullopt;
}

std::optional<DecodeError> read_payload(std::span<const std::uint8_t> payload, Poll& poll) {
  if (payload.size() != poll_bytes) {
    return length_error("poll", payload.size(), poll_bytes, "a poll");
  }
  ByteReader in(payload);
  poll.loop_id = in.u16();
  return std::nullopt;
}

std::optional<DecodeError> read_payload(std::span<const std::uint8_t> payload, Data& data) {
  if (payload.size() < data_fixed_bytes) {
    return length_error("data", payload.size(), data_fixed_bytes, "the fixed part");
  }
  ByteReader in(payload);
  data.loop_id = in.u16();
  data.update_sequence = in.u32();
  data.generation_step = in.i64();
  const std::size_t entries = in.u8();
  const std::size_t needed = data_fixed_bytes + state_entry_bytes * entries;
  if (payload.size() != needed) {
    return length_error("data", payload.size(), needed,
                        fmt::format("a state of {} entries", entries));
  }
  if (entries > UpdateState::capacity()) {
    return error(DecodeErrorCode::bad_field,
                 fmt::format("data.state has {} entries, must be {}..{}", entries,
                             min_state_entries, max_state_entries));
  }
  data.state.resize(entries);
  for (double& x : data.state) {
    x = in.f64();
  }
  return std::nullopt;
}

std::optional<DecodeError> read_payload(std::span<const std::uint8_t> payload, Ack& ack) {
  if (payload.size() != ack_bytes) {
    return length_error("ack", payload.size(), ack_bytes, "an ack");
  }
  ByteReader in(payload);
  ack.loop_id = in.u16();
  ack.acked_update_sequence = in.u32();
  ack.generation_step = in.i64();
  return std::nullopt;
}

template <class P>
std::optional<DecodeError> read_payload_as(std::span<const std::uint8_t> payload, Payload& out) {
  return read_payload(payload, out.emplace<P>());
}

}  // namespace

std::vector<std::uint8_t> encode(const Frame& frame) {
  require_valid(frame);
  const std::size_t payload_bytes = payload_size(frame.payload);
  ByteWriter out(frame_overhead_bytes + payload_bytes);
  out.u8(wire_format_version);
  out.u8(static_cast<std::uint8_t>(frame.type()));
  out.u16(frame.header.sequence);
  out.u16(wire_address(frame.header.source));
  out.u16(wire_address(frame.header.destination));
  out.u16(static_cast<std::uint16_t>(payload_bytes));  // ≤ 16 + 2·1024 (validated)
  std::visit([&out](const auto& payload) { write_payload(out, payload); }, frame.payload);
  out.u16(crc16_kermit(out.bytes()));
  return std::move(out.bytes());
}

std::size_t encoded_size(const Frame& frame) {
  require_valid(frame);
  return encoded_size_unchecked(frame);
}

std::size_t encoded_size_unchecked(const Frame& frame) {
  return frame_overhead_bytes + payload_size(frame.payload);
}

DecodeResult decode(std::span<const std::uint8_t> bytes) noexcept {
  // The version comes first: another version may lay out everything after byte 0 differently.
  if (bytes.empty()) {
    return error(DecodeErrorCode::truncated, "no bytes: a frame starts with its version byte");
  }
  if (bytes[0] != wire_format_version) {
    return error(DecodeErrorCode::bad_version,
                 fmt::format("format version {}, this decoder reads version {} only", bytes[0],
                             wire_format_version));
  }
  if (bytes.size() < frame_overhead_bytes) {
    return error(DecodeErrorCode::truncated,
                 fmt::format("{} bytes, shorter than the {}-byte header and {}-byte CRC",
                             bytes.size(), header_size_bytes, crc_size_bytes));
  }
  ByteReader in(bytes.first(header_size_bytes));
  in.u8();  // version, checked above
  const std::uint8_t type = in.u8();
  MacHeader header;
  header.sequence = in.u16();
  header.source = memory_address(in.u16());
  header.destination = memory_address(in.u16());
  const std::size_t payload_bytes = in.u16();
  const std::size_t frame_bytes = frame_overhead_bytes + payload_bytes;
  if (bytes.size() < frame_bytes) {
    return error(DecodeErrorCode::truncated,
                 fmt::format("{} bytes, the header announces a {}-byte payload and so {} bytes",
                             bytes.size(), payload_bytes, frame_bytes));
  }
  if (bytes.size() > frame_bytes) {
    return error(DecodeErrorCode::trailing_bytes,
                 fmt::format("{} bytes, {} more than the {} the header announces", bytes.size(),
                             bytes.size() - frame_bytes, frame_bytes));
  }

  const std::span<const std::uint8_t> covered = bytes.first(frame_bytes - crc_size_bytes);
  ByteReader trailer(bytes.last(crc_size_bytes));
  const std::uint16_t received_crc = trailer.u16();
  const std::uint16_t computed_crc = crc16_kermit(covered);
  if (received_crc != computed_crc) {
    return error(DecodeErrorCode::bad_crc,
                 fmt::format("CRC-16 is 0x{:04X}, the bytes before it give 0x{:04X}", received_crc,
                             computed_crc));
  }

  const std::span<const std::uint8_t> payload = covered.subspan(header_size_bytes);
  Frame frame{header, Poll{}};
  std::optional<DecodeError> problem;
  switch (type) {
    case static_cast<std::uint8_t>(FrameType::beacon):
      problem = read_payload_as<Beacon>(payload, frame.payload);
      break;
    case static_cast<std::uint8_t>(FrameType::poll):
      problem = read_payload_as<Poll>(payload, frame.payload);
      break;
    case static_cast<std::uint8_t>(FrameType::data):
      problem = read_payload_as<Data>(payload, frame.payload);
      break;
    case static_cast<std::uint8_t>(FrameType::ack):
      problem = read_payload_as<Ack>(payload, frame.payload);
      break;
    default:
      return error(
          DecodeErrorCode::bad_type,
          fmt::format("frame type {} is none of beacon (1), poll (2), data (3), ack (4)", type));
  }
  if (problem) {
    return std::move(*problem);
  }
  if (auto limit = frame_problem(frame)) {
    return error(DecodeErrorCode::bad_field, std::move(*limit));
  }
  if (auto limit = wire_problem(frame)) {
    return error(DecodeErrorCode::bad_field, std::move(*limit));
  }
  return frame;
}

std::optional<std::string> wire_problem(const Frame& frame) {
  if (auto problem = wire_address_problem("header.source", frame.header.source)) return problem;
  if (auto problem = wire_address_problem("header.destination", frame.header.destination)) {
    return problem;
  }
  return std::visit([](const auto& payload) { return wire_payload_problem(payload); },
                    frame.payload);
}

}  // namespace ncsmac::mac
