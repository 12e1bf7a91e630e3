// The packet-level model of the shared wireless channel, used by the simulator (the GNU Radio
// runtime has a real PHY instead). Radios are numbered like MAC addresses: 0 is the gateway,
// i the node of loop i. Every frame is heard by every radio; whether radio r decodes it is
// decided when the frame ends (outcome()), by the first rule that applies:
//   - half-duplex: r is the sender, or r was itself transmitting at some time during the
//     frame, or r's own transmission ended less than turnaround_ns before the frame started
//     (the radio is still switching from transmit to receive) → lost;
//   - collision: another frame overlapped it in time → lost, unless this one captures: its power
//     at r is at least capture_threshold_db above every overlapping frame's, and it started no
//     later than the end of their capture windows (start ≤ other.start + capture window: the
//     preamble, or capture_window_ns when set);
//   - link loss: independently with the link's loss probability, or by a two-state
//     Gilbert–Elliott link whose state changes in continuous time.
// Randomness: each link (sender → receiver, index sender·radio_count + receiver) has a 64-bit
// key, the first output of RandomStream(seed, StreamPurpose::medium, link index, repetition).
// Every random number is a counter-based function of that key (SplitMix64 over the transmission
// id, or over the Gilbert–Elliott sojourn number), so an outcome is a pure function of the
// frames begun so far: it does not depend on which outcomes were asked, how often or in what
// order. Model, parameters and defaults: docs/medium.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>
#include <vector>

#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/core/time.hpp"

namespace ncsmac::medium {

using RadioId = std::uint32_t;  // 0 the gateway, i loop i's node (as mac::NodeAddress)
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
  DurationNs turnaround_ns = 192'000;    // transmit/receive switch of a half-duplex radio
                                         // (802.15.4 aTurnaroundTime: 12 symbols = 192 µs)
  bool capture_enabled = true;
  double capture_threshold_db = 6.0;
  // How long after a frame's start a stronger frame may still start and capture the receiver;
  // unset: preamble_ns (the whole PHY overhead). The GMSK stack's receiver locks on the access
  // code after its 4-byte preamble, so its window is shorter than its overhead
  // (docs/calibration.md, "Capture through the sample-level virtual air").
  std::optional<DurationNs> capture_window_ns;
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

// A frame that no other frame came near (Medium::isolated): what deciding its outcome at any
// receiver needs, kept by the caller after the medium forgets the frame.
struct IsolatedFrame {
  TransmissionId id = 0;
  TimeNs start = 0;
  RadioId sender = 0;
};

class Medium {
 public:
  // Throws std::invalid_argument for an invalid configuration or radio_count outside
  // 1..65536.
  Medium(MediumConfig config, std::size_t radio_count, std::uint64_t seed,
         std::uint64_t repetition = 0);

  // Overrides the link from `sender` to `receiver` (directional). Links are fixed for a run:
  // call before the first begin() (std::logic_error afterwards).
  void set_link(RadioId sender, RadioId receiver, const LinkModel& link);
  // The model of the link from `sender` to `receiver` (the override or the default link);
  // std::out_of_range for a radio id ≥ radio_count.
  const LinkModel& link(RadioId sender, RadioId receiver) const;

  DurationNs airtime(std::size_t frame_bytes) const;

  // `sender` transmits a frame of `frame_bytes` from `start` for airtime(frame_bytes). Call it
  // when the frame goes on the air, in event order. Throws std::logic_error unless `start` is
  // at or after: the previous begin()'s start (starts are non-decreasing), the end of every
  // frame whose outcome was already asked (so no answer can change later), the time of the
  // last forget_before(), and busy_until(sender) (a radio sends one frame at a time).
  // std::out_of_range if sender ≥ radio_count. Ids count up from 0 in begin() order.
  TransmissionId begin(TimeNs start, RadioId sender, std::size_t frame_bytes);
  // The same with the airtime given by the caller (> 0), for a runtime that overrides
  // airtimes (the ideal preset: "a data frame fills its slot").
  TransmissionId begin_with_airtime(TimeNs start, RadioId sender, DurationNs airtime);
  TimeNs end_time(TransmissionId id) const { return at(id).end; }
  RadioId sender(TransmissionId id) const { return at(id).sender; }

  // Whether `receiver` decodes transmission `id`. Ask at or after end_time(id), before
  // forget_before() drops it; the answer is the same whenever and however often it is asked.
  // Cost: proportional to the frames that start within max airtime + turnaround_ns before
  // `id` and before its end. std::out_of_range for an unknown or forgotten id.
  Reception outcome(TransmissionId id, RadioId receiver);
  // Ask at end_time(id), as outcome(): when no other frame started within max airtime +
  // turnaround_ns before `id` or before its end, so that at every receiver but the sender only
  // the link decides, the record for isolated_outcome(); else nullopt.
  std::optional<IsolatedFrame> isolated(TransmissionId id);
  // outcome(frame.id, receiver) of an isolated frame, whenever asked (the frame may be
  // forgotten): half-duplex at the sender, else the link's draw.
  Reception isolated_outcome(const IsolatedFrame& frame, RadioId receiver);
  // Whether the link from `sender` to `receiver` never loses a frame (loss probability 0 and
  // no Gilbert–Elliott states): an isolated frame then always reaches `receiver`.
  bool lossless(RadioId sender, RadioId receiver) const;

  // True while `radio` transmits at `time` (start ≤ time < end). Times before the radio's
  // last transmission are answered from the transmissions still kept (see forget_before()).
  bool transmitting(RadioId radio, TimeNs time) const;
  // When `radio`'s last transmission ends (its radio is busy until then), or nullopt.
  std::optional<TimeNs> busy_until(RadioId radio) const;

  // Drops transmissions that ended before `time` and can no longer matter to a frame that may
  // still be asked about. Keeps memory bounded in long runs, also under a load whose frames
  // overlap without a gap. Call it with the current time (or earlier): later frames must not
  // start before `time`. The outcomes of frames that ended before `time` may no longer be asked
  // (they may be dropped, or kept for a later frame's sake with their own earlier ones gone);
  // the outcome of every frame that ends at or after `time`, and of every future frame, stays
  // exact: a frame is dropped only together with all earlier ones and only if it ends (plus
  // turnaround_ns) no later than the earliest start among those frames.
  void forget_before(TimeNs time);

  // How many transmissions are kept (for tests and memory accounting).
  std::size_t kept_transmissions() const { return transmissions_.size(); }
  std::size_t radio_count() const { return radio_count_; }
  const MediumConfig& config() const { return config_; }
  // The capture window in effect: capture_window_ns, or preamble_ns without it.
  DurationNs capture_window() const { return config_.capture_window_ns.value_or(config_.preamble_ns); }

 private:
  struct Transmission {
    TimeNs start;
    TimeNs end;
    RadioId sender;
  };
  // A link's Gilbert–Elliott sample path, held as a cursor on its sojourns: sojourn j lasts
  // [from, to) ns; sojourn 0 starts at time 0 in the state drawn from the stationary law, and
  // the states alternate. Durations are integer ns drawn from the counter-based stream, so the
  // cursor walks forwards and backwards exactly and the path does not depend on the walk.
  struct GilbertElliottPath {
    std::uint64_t key = 0;
    std::uint64_t sojourn = 0;
    TimeNs from = 0;
    TimeNs to = 0;
    bool first_bad = false;
  };

  const Transmission& at(TransmissionId id) const {
    if (id < first_id_ || id - first_id_ >= transmissions_.size()) throw_unknown(id);
    return transmissions_[static_cast<std::size_t>(id - first_id_)];
  }
  [[noreturn]] void throw_unknown(TransmissionId id) const;
  [[noreturn]] void throw_bad_begin(TimeNs start, RadioId sender, DurationNs duration) const;
  std::uint64_t link_index(RadioId sender, RadioId receiver) const;
  // link() for radios known to exist (outcome's sender and receiver): the star's links from
  // their vectors inline, any other one by other_link.
  const LinkModel& link_of(RadioId sender, RadioId receiver) const {
    if (receiver == 0) return links_to_zero_[sender];
    if (sender == 0) return links_from_zero_[receiver];
    return other_link(sender, receiver);
  }
  const LinkModel& other_link(RadioId sender, RadioId receiver) const;
  std::uint64_t link_key(std::uint64_t link_index) const;
  // link_key of sender → receiver, kept for links to and from radio 0 (every link a star
  // around the gateway uses; one per outcome with a loss probability).
  std::uint64_t cached_link_key(RadioId sender, RadioId receiver);
  // The link-loss rule of outcome(), for a frame that nothing overlapped at `receiver`.
  [[gnu::always_inline]] Reception link_outcome(const IsolatedFrame& frame, RadioId receiver,
                                                const LinkModel& own);
  bool gilbert_elliott_bad(std::uint64_t link_index, const GilbertElliott& model, TimeNs time);

  static constexpr TimeNs kNever = std::numeric_limits<TimeNs>::min();

  MediumConfig config_;
  std::size_t radio_count_;
  std::uint64_t seed_;
  std::uint64_t repetition_;
  // By start time; front is the oldest kept. A vector, not a deque: outcome() indexes it in its
  // scans, and forget_before() erases a prefix rarely (the frames kept after it are few).
  std::vector<Transmission> transmissions_;
  TransmissionId first_id_ = 0;             // id of transmissions_.front()
  // Link models: the links to and from radio 0 in vectors indexed by the other radio (an
  // outcome looks one or more of them up: no hashing), overrides of any other link by link
  // index.
  std::vector<LinkModel> links_to_zero_;
  std::vector<LinkModel> links_from_zero_;
  std::unordered_map<std::uint64_t, LinkModel> other_links_;
  std::vector<std::optional<std::uint64_t>> keys_to_zero_, keys_from_zero_;
  std::unordered_map<std::uint64_t, GilbertElliottPath> paths_;  // GE links asked about
  std::vector<TimeNs> last_start_;  // per radio: its last transmission, or kNever
  std::vector<TimeNs> last_end_;
  DurationNs max_airtime_ = 0;      // longest frame begun so far
  TimeNs latest_start_ = kNever;    // start of the last begin()
  TimeNs asked_until_ = kNever;     // latest end of a frame whose outcome was asked
  TimeNs forgotten_until_ = kNever; // latest forget_before() time
};

}  // namespace ncsmac::medium
