// The virtual air without I/O: the simulator's packet-level medium (medium/medium.hpp) fed
// with frames as they arrive in real time. Radios hand it timed transmissions (hear): a frame
// begins at the start its radio asked for, or when the air hears it if that start has passed
// (the envelope came late: counted, with its lateness), and ends one airtime later; at its end every radio that decodes it, by the medium's rules (half-duplex,
// collisions with capture, link loss, Gilbert–Elliott), gets it: every radio but the sender
// for a broadcast frame, the destination alone otherwise, as in the simulator. The links are
// set as the simulator sets them (default link, rx_power_spread_db draw, loop uplinks), so a
// frame's fate depends on the same random keys.
//
// It also measures each node's slot-start error against the gateway's beacon clock: a data
// frame's start, less the processing delay its radio added on purpose, against the nearest
// slot start of the grid the last beacon set (the beacon's end plus whole slots, where a node
// synchronises, mac/slot_clock.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/medium/medium.hpp"
#include "ncsmac/testbed/testbed_setup.hpp"
#include "ncsmac/testbed/timing_samples.hpp"

namespace ncsmac::testbed {

// What the simulator counts per loop at the gateway (sim::LoopResult), for data frames.
struct AirLoopCounters {
  std::uint64_t transmissions = 0;
  std::uint64_t deliveries = 0;
  std::uint64_t collisions = 0;
  std::uint64_t link_losses = 0;
  std::uint64_t half_duplex_losses = 0;
};

// What became of a frame at its end, over the radios meant to receive it: its destination, or
// every radio but the sender for a broadcast. A frame that no intended receiver decoded is
// named by the medium's reason at the lowest-numbered of them.
enum class AirOutcome : std::uint8_t {
  delivered = 1,         // every intended receiver decoded it
  partly_delivered = 2,  // a broadcast that some, not all, receivers decoded
  collided = 3,          // overlapped by another frame, not captured
  link_loss = 4,         // lost on the link (independent or Gilbert-Elliott loss)
  half_duplex = 5,       // the receiver was transmitting
};
inline constexpr std::size_t air_outcome_count = 5;
// "delivered", "partly_delivered", "collided", "link_loss", "half_duplex".
const char* name(AirOutcome outcome);

// One frame on the air, as it ended: for the capture (testbed/air_capture.hpp).
struct AirFrameRecord {
  TimeNs start = 0;  // on the air's clock, after any clamp
  DurationNs airtime = 0;
  std::uint16_t sender = 0;
  AirOutcome outcome = AirOutcome::delivered;
  std::vector<std::uint16_t> receivers;  // the radios that decoded it, ascending
  mac::Frame frame;
};

struct AirDelivery {
  std::uint16_t receiver = 0;  // 0 the gateway, i loop i's node
  DurationNs airtime = 0;      // the frame's, as its sender gave it
  TimeNs end = 0;              // when the frame ended on the air
  mac::Frame frame;
};

class VirtualAir {
 public:
  explicit VirtualAir(const TestbedSetup& setup);

  // Radio `sender` hands the air, at `now`, `frame` to go on the air at `start`: it begins
  // then (advance), or at `now` if `start` has passed; start_lateness() records max(0, now −
  // start) and late_starts() counts the late ones. Frames begin in the order of their starts.
  void hear(TimeNs now, TimeNs start, std::uint16_t sender, DurationNs airtime,
            DurationNs added_delay, const mac::Frame& frame);
  // The next instant the air acts at: a heard frame's start or a frame's end; nullopt for none.
  std::optional<TimeNs> next_event() const;
  // Begins every heard frame and finishes every frame on the air (finish) due at or before
  // `now`, in time order (at equal times the end first).
  void advance(TimeNs now, std::vector<AirDelivery>& out,
               std::vector<AirFrameRecord>* records = nullptr);

  // Radio `sender` (0..N) puts `frame` on the air, heard at `now`, for `airtime`. A start
  // that would go before the medium allows (the sender's previous frame has not ended on the
  // air's clock, or an earlier frame already began later) is moved to the earliest allowed
  // time and counted in clamped_starts(). std::out_of_range for a sender above N.
  void begin(TimeNs now, std::uint16_t sender, DurationNs airtime, DurationNs added_delay,
             const mac::Frame& frame);
  // When the next frame on the air ends, or nullopt.
  std::optional<TimeNs> next_end() const;
  // Appends the deliveries of every frame that ended at or before `now`, in end order, and,
  // given `records`, one record per such frame.
  void finish(TimeNs now, std::vector<AirDelivery>& out,
              std::vector<AirFrameRecord>* records = nullptr);

  const AirLoopCounters& loop_counters(mac::LoopId loop) const { return loops_.at(loop - 1); }
  std::uint64_t transmissions() const { return transmissions_; }
  std::uint64_t clamped_starts() const { return clamped_; }
  // Frames of `type` that ended with `outcome`.
  std::uint64_t frame_count(mac::FrameType type, AirOutcome outcome) const {
    return outcomes_.at(static_cast<std::size_t>(type) - 1)
        .at(static_cast<std::size_t>(outcome) - 1);
  }
  // |error| of every data frame sent while the nodes had a beacon grid, in scenario ns.
  const TimingSamples& slot_start_errors() const { return slot_errors_; }
  // How late each heard frame reached the air after its wanted start (0 when in time).
  const TimingSamples& start_lateness() const { return start_lateness_; }
  std::uint64_t late_starts() const { return late_starts_; }

 private:
  struct Heard {
    TimeNs start;
    std::uint16_t sender;
    DurationNs airtime;
    DurationNs added_delay;
    mac::Frame frame;
  };
  struct OnAir {
    medium::TransmissionId id;
    TimeNs start;
    TimeNs end;
    DurationNs airtime;
    std::uint16_t sender;
    mac::Frame frame;
  };
  std::size_t radio_count_;
  medium::Medium medium_;
  std::deque<Heard> heard_;    // the frames heard and not yet begun, by start (then arrival)
  std::vector<OnAir> on_air_;  // the frames begun and not yet finished
  std::vector<AirLoopCounters> loops_;
  std::uint64_t transmissions_ = 0;
  std::uint64_t clamped_ = 0;
  std::array<std::array<std::uint64_t, air_outcome_count>, 4> outcomes_{};  // [type][outcome]
  std::vector<std::uint16_t> receivers_;  // of the frame being finished
  TimeNs latest_start_ = 0;
  std::vector<TimeNs> busy_until_;
  std::optional<TimeNs> grid_origin_;  // end of the last beacon: a slot start on the grid
  DurationNs slot_ns_ = 0;
  TimingSamples slot_errors_;
  TimingSamples start_lateness_;
  std::uint64_t late_starts_ = 0;
  std::uint64_t frames_since_forget_ = 0;
};

}  // namespace ncsmac::testbed
