// The packet-level model of the shared wireless channel, used by the simulator (the GNU Radio
// runtime has a real PHY instead). Radios are numbered like MAC addresses: 0 is the gateway,
// i the node of loop i. Every frame is heard by every radio; whether radio r decodes it is
// decided when the frame ends (outcome()):
//   - half-duplex: r was itself transmitting at some time during the frame → lost;
//   - collision: another frame overlapped it at r → lost, unless this one captures: its power
//     at r is at least capture_threshold_db above every overlapping frame's, and it started no
//     later than the end of their preambles;
//   - link loss: independently with the link's loss probability, or by a two-state
//     Gilbert–Elliott link whose state changes in continuous time.
// Randomness comes from one RandomStream per link (seed, StreamPurpose::medium, link), so
// outcomes do not depend on the order they are asked in.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/core/time.hpp"

namespace ncsmac::medium {

using RadioId = std::uint16_t;
using TransmissionId = std::uint64_t;

// A two-state link: in the good state frames are lost with loss_good, in the bad state with
// loss_bad; the state holds for exponentially distributed times with the given means.
struct GilbertElliott {
  double mean_good_s = 1.0;
  double mean_bad_s = 0.1;
  double loss_good = 0.0;
  double loss_bad = 1.0;
};

struct LinkModel {
  double rx_power_dbm = -60.0;    // received power of the sender's frames at the receiver
  double loss_probability = 0.0;  // independent loss per frame, 0..1 (ignored if gilbert_elliott)
  std::optional<GilbertElliott> gilbert_elliott;
};

struct MediumConfig {
  double bit_rate_bps = 250'000.0;       // PHY bit rate (IEEE 802.15.4 O-QPSK: 250 kbit/s)
  DurationNs preamble_ns = 192'000;      // PHY overhead on the air (802.15.4: 6 bytes = 192 µs)
  DurationNs turnaround_ns = 192'000;    // receive-to-transmit switch of a half-duplex radio
  bool capture_enabled = true;
  double capture_threshold_db = 6.0;
  LinkModel default_link;                // for every (sender, receiver) pair not overridden
  // Frames of `frame_bytes` take airtime preamble + 8·bytes / bit rate; `fixed_airtime_ns`, when
  // set, replaces that for every frame (the "ideal" preset: a data frame fills its slot).
  std::optional<DurationNs> fixed_airtime_ns;
};

enum class Reception : std::uint8_t {
  received,
  half_duplex,  // the receiver was transmitting during the frame
  collision,    // overlapped at the receiver and did not capture
  link_loss,    // lost by the link model
};

class Medium {
 public:
  Medium(MediumConfig config, std::size_t radio_count, std::uint64_t seed,
         std::uint64_t repetition = 0);

  // Overrides the link from `sender` to `receiver`.
  void set_link(RadioId sender, RadioId receiver, const LinkModel& link);

  DurationNs airtime(std::size_t frame_bytes) const;

  // `sender` transmits a frame of `frame_bytes` from `start` for airtime(frame_bytes).
  // Transmissions must begin in non-decreasing start order.
  TransmissionId begin(TimeNs start, RadioId sender, std::size_t frame_bytes);
  TimeNs end_time(TransmissionId id) const;
  RadioId sender(TransmissionId id) const;

  // Whether `receiver` decodes transmission `id`. Ask at or after end_time(id), before
  // forget_before() drops it; the answer is the same whenever and however often it is asked.
  Reception outcome(TransmissionId id, RadioId receiver);

  // True while `radio` transmits at `time` (start ≤ time < end).
  bool transmitting(RadioId radio, TimeNs time) const;
  // When `radio`'s last transmission ends (its radio is busy until then), or nullopt.
  std::optional<TimeNs> busy_until(RadioId radio) const;

  // Drops every transmission that ended before `time` and can no longer overlap a frame that
  // is still to be asked about. Keeps memory bounded in long runs.
  void forget_before(TimeNs time);

  const MediumConfig& config() const { return config_; }

 private:
  struct Transmission;
  struct LinkState;
  // (implementation detail, defined in medium.cpp)
  MediumConfig config_;
  std::size_t radio_count_;
  std::uint64_t seed_;
  std::uint64_t repetition_;
  std::vector<Transmission> transmissions_;  // by start time; front is the oldest kept
  TransmissionId first_id_ = 0;              // id of transmissions_.front()
  std::vector<LinkState> links_;             // created on demand
};

}  // namespace ncsmac::medium
