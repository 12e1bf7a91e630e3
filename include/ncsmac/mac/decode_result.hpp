// What mac::decode() gives back: a frame, or why the bytes are not one. A receiver drops a
// frame that fails to decode and may count the reason (a collision usually shows as bad_crc).
#pragma once

#include <string>
#include <utility>
#include <variant>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

// Listed in the order decode() checks; the first failed check decides the code.
enum class DecodeErrorCode {
  bad_version,     // byte 0 is not the version this decoder reads (docs/wire-format.md)
  truncated,       // fewer bytes than the header, or than the header's payload length asks for
  trailing_bytes,  // more bytes than header + payload length + CRC
  bad_crc,         // the CRC-16 trailer does not match the bytes before it
  bad_type,        // the type byte is no FrameType
  bad_length,      // the payload length does not fit the type's fields and counts
  bad_field,       // a field breaks the limits of mac/frame.hpp (see frame_problem())
};

constexpr const char* name(DecodeErrorCode code) {
  switch (code) {
    case DecodeErrorCode::bad_version:
      return "bad_version";
    case DecodeErrorCode::truncated:
      return "truncated";
    case DecodeErrorCode::trailing_bytes:
      return "trailing_bytes";
    case DecodeErrorCode::bad_crc:
      return "bad_crc";
    case DecodeErrorCode::bad_type:
      return "bad_type";
    case DecodeErrorCode::bad_length:
      return "bad_length";
    case DecodeErrorCode::bad_field:
      return "bad_field";
  }
  return "unknown";
}

struct DecodeError {
  DecodeErrorCode code;
  std::string message;  // one sentence for logs, with the offending values
};

class DecodeResult {
 public:
  DecodeResult(Frame frame) : value_(std::move(frame)) {}        // NOLINT: implicit on purpose
  DecodeResult(DecodeError error) : value_(std::move(error)) {}  // NOLINT: implicit on purpose

  bool ok() const { return std::holds_alternative<Frame>(value_); }
  explicit operator bool() const { return ok(); }

  // Precondition ok(); otherwise std::bad_variant_access.
  const Frame& frame() const& { return std::get<Frame>(value_); }
  Frame&& frame() && { return std::get<Frame>(std::move(value_)); }
  // Precondition !ok(); otherwise std::bad_variant_access.
  const DecodeError& error() const { return std::get<DecodeError>(value_); }

 private:
  std::variant<Frame, DecodeError> value_;
};

}  // namespace ncsmac::mac
