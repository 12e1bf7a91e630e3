// Every registered protocol's machines under what a real-time runtime and a radio produce. The
// test is its own tiny runtime: the factory's gateway and N = 4 nodes on an ideal broadcast
// channel (every frame a machine transmits reaches every other machine through encode() and
// decode(), no collisions), timers fired from next_wakeup(), plants handing over an update
// every T_s. A calm phase, a hostile phase, a calm phase:
//
//   0 s        1 s                                            3 s                     5 s
//   |  calm    |  hostile                                     |  calm: progress       |
//              |  timers late by 0..3 slots, frames duplicated, delayed 1..6 ms      |
//              |  (reordered), forged frames, garbage and corrupted bytes, spurious  |
//              |  timer calls and updates at one `now`                               |
//              |      1.5 s ── 1.55 s: the clock stands still (every call gets 1.5 s) |
//              |               2 s ─────── 2.6 s: every gateway frame is lost        |
//
// After every call it checks:
//   - no call throws (the machines' own contract errors included: the runtime keeps the
//     contract);
//   - deadlines: after a call at `now`, next_wakeup() is nullopt, ≥ now, or the overdue time
//     it already was (a timer the runtime has not fired yet); after handle_timer(now) on a
//     due timer it is nullopt or > now (firing a timer consumes it: no livelock at one now);
//   - an early handle_timer call (the clock stood still, or a spurious wakeup) and a frame from
//     a stranger, of a loop beyond N or for another loop add no action and leave next_wakeup()
//     as it was; a handle_update that returned false changed neither;
//   - every frame a machine sends keeps mac::frame_problem; a node sends only data frames of
//     its own loop, from its address to the gateway, carrying an update its plant handed over;
//     the gateway sends no data and delivers only updates some node transmitted;
//   - corrupted bytes (a flipped bit, a cut tail) never decode; random bytes that do decode
//     re-encode to themselves (the format is canonical), and are not delivered;
//   - progress: after the hostile phase every loop's updates keep arriving, at most
//     kProgressBound apart (justified there); during it at most the blackout longer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/linalg.hpp"
#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/mac/wire_format.hpp"

namespace ncsmac::mac {
namespace {

constexpr std::size_t kLoops = 4;
constexpr DurationNs kSamplePeriod = 10 * kMillisecond;  // T_s = one slot (paper)
constexpr DurationNs kSlot = 10 * kMillisecond;
constexpr TimeNs kHostileStart = 1 * kSecond;
constexpr TimeNs kHostileEnd = 3 * kSecond;
constexpr TimeNs kFreezeStart = 1500 * kMillisecond;
constexpr TimeNs kFreezeEnd = 1550 * kMillisecond;
constexpr TimeNs kBlackoutStart = 2 * kSecond;
constexpr TimeNs kBlackoutEnd = 2600 * kMillisecond;  // three beacon frames of 200 ms
constexpr TimeNs kEnd = 5 * kSecond;
constexpr DurationNs kAirDelay = 1 * kMillisecond;  // processing and airtime, calm
constexpr std::uint64_t kMaxExtraDelayMs = 5;       // hostile: 1..6 ms, whole ms (ties at one now)
constexpr DurationNs kMaxLateness = 3 * kSlot;
constexpr NodeAddress kStranger = 0x0100;  // no machine of this network
// After the hostile phase a loop's updates arrive at most this far apart. The slowest rules:
// the scheduled mechanisms resume at the next beacon (≤ one 200 ms frame) and then give every
// loop a slot per frame (RR: every N-th slot; MEF: 20 slots for 4 loops, a loop's predicted
// error grows until it is picked); polling answers in 2 ms and times out after 12 ms, and an
// unpolled loop's estimated age grows until it ranks first. Random access on a channel without
// collisions delivers whenever a node sends: SA with p = 1/4 per slot, ADRA once Δ̂ ≥ δ
// (≤ 1.5·N + 1 = 7 periods) with its p; the chance that 100 slots pass without a send is below
// 0.75^93 < 1e-11 for both. 1 s = 100 slots covers each with room; the seeds are fixed.
constexpr DurationNs kProgressBound = 1 * kSecond;

ProtocolSpec spec_of(const std::string& protocol) {
  ProtocolSpec spec;
  spec.name = protocol;
  return spec;
}

enum class Entry { start, update, frame, timer };

const char* name(Entry entry) {
  switch (entry) {
    case Entry::start:
      return "start";
    case Entry::update:
      return "handle_update";
    case Entry::frame:
      return "handle_frame";
    case Entry::timer:
      return "handle_timer";
  }
  return "?";
}

enum class Bytes {
  genuine,    // a machine transmitted them
  forged,     // a well-formed frame no machine of the network should act on
  corrupted,  // a genuine frame with a bit flipped or its tail cut: must not decode
  random,     // random bytes: decode may (rarely) accept them; never delivered
};

struct Pending {
  enum class Kind { sample, bytes } kind = Kind::sample;
  std::size_t target = 0;  // machine: 0 the gateway, i loop i's node
  Bytes bytes_kind = Bytes::genuine;
  std::vector<std::uint8_t> bytes;
  Step step = 0;  // sample
};

struct Delivery {
  TimeNs at = 0;
  Data update;
};

class HostileNetwork {
 public:
  HostileNetwork(const std::string& protocol, std::uint64_t seed)
      : factory_(spec_of(protocol), MacNetwork{kLoops, kSamplePeriod}),
        model_(Matrix::Constant(1, 1, 1.1), Matrix::Constant(1, 1, 1.0)),
        hostility_(seed, StreamPurpose::test, 1),
        garbage_(seed, StreamPurpose::test, 2),
        wakeup_(kLoops + 1),
        fire_at_(kLoops + 1),
        handed_(kLoops + 1),
        transmitted_(kLoops + 1) {
    std::vector<const ErrorModel*> models;
    if (factory_.needs_error_models()) models.assign(kLoops, &model_);
    gateway_ = factory_.make_gateway(models);
    for (std::size_t loop = 1; loop <= kLoops; ++loop) {
      nodes_.push_back(factory_.make_node(static_cast<LoopId>(loop),
                                          RandomStream(seed, StreamPurpose::mac_node, loop)));
      Pending sample;
      sample.kind = Pending::Kind::sample;
      sample.target = loop;
      sample.step = 1;
      // Loop i samples i ms after the slot grid: the plants are not aligned with each other.
      schedule(kSamplePeriod + static_cast<DurationNs>(loop) * kMillisecond, std::move(sample));
    }
  }

  void run() {
    call(0, Entry::start, 0, [&](MacActions& out) { gateway_->start(0, out); });
    while (true) {
      const TimeNs event_at = events_.empty() ? kEnd : events_.begin()->first.first;
      std::size_t timer_machine = 0;
      TimeNs timer_at = kEnd;
      for (std::size_t m = 0; m <= kLoops; ++m) {
        if (fire_at_[m] && *fire_at_[m] < timer_at) {
          timer_at = *fire_at_[m];
          timer_machine = m;
        }
      }
      const TimeNs t = std::min(event_at, timer_at);
      if (t >= kEnd) break;
      // A calm run makes about 10^4 calls; frames that breed frames would never end.
      if (++calls_ > kMaxCalls) {
        violation(0, t, "runaway: more than " + std::to_string(kMaxCalls) + " events");
        break;
      }
      if (event_at <= timer_at) {  // samples and frames at an instant before its timers
        auto first = events_.begin();
        Pending pending = std::move(first->second);
        events_.erase(first);
        process(t, pending);
      } else {
        fire_timer(t, timer_machine);
      }
    }
  }

  std::vector<std::string> violations;
  std::vector<Delivery> deliveries;
  std::uint64_t late_timers = 0;
  std::uint64_t early_timer_calls = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t forged = 0;
  std::uint64_t corrupted_rejected = 0;
  std::uint64_t random_rejected = 0;
  std::uint64_t random_accepted = 0;
  std::uint64_t lost_gateway_frames = 0;
  std::uint64_t frozen_calls = 0;

 private:
  static bool hostile(TimeNs t) { return t >= kHostileStart && t < kHostileEnd; }
  // The `now` the runtime passes: its clock stands still during the freeze.
  static TimeNs clock(TimeNs t) { return t >= kFreezeStart && t < kFreezeEnd ? kFreezeStart : t; }

  void violation(std::size_t machine, TimeNs now, const std::string& what) {
    if (violations.size() >= 1000) return;  // enough to read; the first ones matter
    std::ostringstream message;
    message << "machine " << machine << " at " << now << " ns: " << what;
    violations.push_back(message.str());
  }

  std::optional<TimeNs> wakeup_of(std::size_t machine) const {
    return machine == 0 ? gateway_->next_wakeup() : nodes_[machine - 1]->next_wakeup();
  }

  void schedule(TimeNs at, Pending pending) {
    events_.emplace(std::make_pair(at, next_order_++), std::move(pending));
  }

  // Calls `body` on `machine`, checks what it did and carries out its actions. `quiet`: the
  // call must add no action and leave next_wakeup() unchanged. Returns false if it threw.
  template <typename Body>
  bool call(std::size_t machine, Entry entry, TimeNs t, Body body, bool quiet = false,
            bool due_timer = false) {
    const TimeNs now = clock(t);
    if (now != t) ++frozen_calls;
    const std::optional<TimeNs> before = wakeup_of(machine);
    MacActions out;
    bool changed = true;
    try {
      if constexpr (std::is_same_v<decltype(body(out)), bool>) {
        changed = body(out);
      } else {
        body(out);
      }
    } catch (const std::exception& error) {
      violation(machine, now, std::string(name(entry)) + " threw: " + error.what());
      return false;
    }
    const std::optional<TimeNs> after = wakeup_of(machine);
    if (after && *after < now && after != before) {
      violation(machine, now, std::string(name(entry)) + " moved next_wakeup into the past, to " +
                                  std::to_string(*after));
    }
    if (due_timer && after && *after <= now) {
      violation(machine, now, "handle_timer on a due timer left next_wakeup at " +
                                  std::to_string(*after) + " (not consumed)");
    }
    if ((quiet || !changed) && (!out.empty() || after != before)) {
      violation(machine, now,
                std::string(name(entry)) +
                    (quiet ? " should have done nothing" : " returned false") + " but sent " +
                    std::to_string(out.transmit.size()) + " frames, delivered " +
                    std::to_string(out.deliver.size()) + " or moved next_wakeup");
    }
    take_actions(machine, t, now, out);
    refresh_timer(machine, t);
    return true;
  }

  // Plans the timer of `machine` for the wakeup it now asks for, late by 0..kMaxLateness while
  // hostile; an unchanged wakeup keeps its plan.
  void refresh_timer(std::size_t machine, TimeNs t) {
    const std::optional<TimeNs> wakeup = wakeup_of(machine);
    if (wakeup == wakeup_[machine]) return;
    wakeup_[machine] = wakeup;
    if (!wakeup) {
      fire_at_[machine].reset();
      return;
    }
    DurationNs late = 0;
    if (hostile(t)) {
      late = static_cast<DurationNs>(
          hostility_.below(static_cast<std::uint64_t>(kMaxLateness) + 1));
      if (late > 0) ++late_timers;
    }
    fire_at_[machine] = std::max(*wakeup, t) + late;
  }

  void fire_timer(TimeNs t, std::size_t machine) {
    const TimeNs now = clock(t);
    const auto timer = [&](MacActions& out) {
      if (machine == 0) {
        gateway_->handle_timer(now, out);
      } else {
        nodes_[machine - 1]->handle_timer(now, out);
      }
    };
    const std::optional<TimeNs> wakeup = wakeup_of(machine);
    if (!wakeup || now < *wakeup) {
      // The clock stands still: the call comes early and must do nothing; fire again once the
      // clock moves.
      ++early_timer_calls;
      call(machine, Entry::timer, t, timer, true);
      fire_at_[machine] = std::max(t + 1, kFreezeEnd);
      return;
    }
    call(machine, Entry::timer, t, timer, false, true);
    if (const std::optional<TimeNs> left = wakeup_of(machine); left && *left <= now) {
      fire_at_[machine] = t + kMillisecond;  // reported above; move on instead of spinning
      return;
    }
    // Spurious wakeups at the same now: each is an early call.
    if (hostile(t) && hostility_.bernoulli(0.25)) {
      const std::uint64_t repeats = 1 + hostility_.below(3);
      for (std::uint64_t k = 0; k < repeats; ++k) {
        ++early_timer_calls;
        call(machine, Entry::timer, t, timer, true);
      }
    }
  }

  void process(TimeNs t, Pending& pending) {
    if (pending.kind == Pending::Kind::sample) {
      hand_sample(t, pending);
      return;
    }
    const DecodeResult decoded = decode(pending.bytes);
    if (!decoded) {
      if (pending.bytes_kind == Bytes::genuine || pending.bytes_kind == Bytes::forged) {
        violation(pending.target, t, "an encoded frame did not decode: " + decoded.error().message);
      }
      if (pending.bytes_kind == Bytes::corrupted) ++corrupted_rejected;
      if (pending.bytes_kind == Bytes::random) ++random_rejected;
      return;
    }
    if (pending.bytes_kind == Bytes::corrupted) {
      violation(pending.target, t, "corrupted bytes decoded");
      return;
    }
    if (pending.bytes_kind == Bytes::random) {
      ++random_accepted;
      if (encode(decoded.frame()) != pending.bytes) {
        violation(pending.target, t, "random bytes decoded to a frame of another encoding");
      }
      return;
    }
    const Frame& frame = decoded.frame();
    const TimeNs now = clock(t);
    const bool quiet = pending.bytes_kind == Bytes::forged;
    if (pending.target == 0) {
      call(0, Entry::frame, t,
           [&](MacActions& out) { gateway_->handle_frame(now, frame, out); }, quiet);
    } else {
      NodeMac& node = *nodes_[pending.target - 1];
      call(pending.target, Entry::frame, t,
           [&](MacActions& out) { node.handle_frame(now, frame, out); }, quiet);
    }
  }

  void hand_sample(TimeNs t, const Pending& pending) {
    const std::size_t loop = pending.target;
    Data update;
    update.loop_id = static_cast<LoopId>(loop);
    update.update_sequence = static_cast<std::uint32_t>(pending.step);
    update.generation_step = pending.step;
    update.state = {std::sin(0.1 * static_cast<double>(pending.step) + static_cast<double>(loop))};
    handed_[loop][update.update_sequence] = update;
    NodeMac& node = *nodes_[loop - 1];
    const TimeNs now = clock(t);
    const auto hand = [&](MacActions& out) { return node.handle_update(now, update, out); };
    call(loop, Entry::update, t, hand);
    // The plant's driver hands the same update again at the same now.
    if (hostile(t) && hostility_.bernoulli(0.1)) call(loop, Entry::update, t, hand);
    if (hostile(t) && hostility_.bernoulli(0.05)) inject_forged(t);

    Pending next = pending;
    next.step = pending.step + 1;
    schedule(t + kSamplePeriod, std::move(next));
  }

  // What a node may send: data of its own loop, from its address to the gateway, carrying an
  // update its plant handed over. The gateway sends no data.
  void check_sent(std::size_t machine, TimeNs now, const Frame& frame) {
    const auto* data = std::get_if<Data>(&frame.payload);
    if (machine == 0) {
      if (data != nullptr) violation(0, now, "the gateway sent a data frame");
      if (frame.header.source != gateway_address) violation(0, now, "gateway frame's source");
      return;
    }
    if (data == nullptr) {
      violation(machine, now, std::string("a node sent a ") + mac::name(frame.type()) + " frame");
      return;
    }
    if (data->loop_id != machine || frame.header.source != node_address(data->loop_id) ||
        frame.header.destination != gateway_address) {
      violation(machine, now, "a node sent data of loop " + std::to_string(data->loop_id) +
                                  " from " + std::to_string(frame.header.source) + " to " +
                                  std::to_string(frame.header.destination));
      return;
    }
    const auto handed = handed_[machine].find(data->update_sequence);
    if (handed == handed_[machine].end() || !(handed->second == *data)) {
      violation(machine, now, "a node sent an update its plant never handed over");
      return;
    }
    transmitted_[machine][data->update_sequence] = true;
  }

  void take_actions(std::size_t machine, TimeNs t, TimeNs now, const MacActions& out) {
    for (const Frame& frame : out.transmit) {
      if (const auto problem = frame_problem(frame)) {
        violation(machine, now, "sent an invalid frame: " + *problem);
        continue;
      }
      check_sent(machine, now, frame);
      broadcast(machine, t, encode(frame));
    }
    for (const Data& update : out.deliver) {
      if (machine != 0) {
        violation(machine, now, "a node delivered an update");
        continue;
      }
      const bool known = update.loop_id >= 1 && update.loop_id <= kLoops &&
                         transmitted_[update.loop_id].count(update.update_sequence) != 0 &&
                         handed_[update.loop_id][update.update_sequence] == update;
      if (!known) {
        violation(0, now, "the gateway delivered an update of loop " +
                              std::to_string(update.loop_id) + " step " +
                              std::to_string(update.generation_step) + " no node transmitted");
        continue;
      }
      deliveries.push_back({t, update});
    }
  }

  DurationNs delay(TimeNs t) {
    if (!hostile(t)) return kAirDelay;
    return kAirDelay + static_cast<DurationNs>(hostility_.below(kMaxExtraDelayMs + 1)) * kMillisecond;
  }

  // The bytes reach every other machine, after a delay; while hostile some twice, some with a
  // corrupted or a random copy besides; none of the gateway's during the blackout.
  void broadcast(std::size_t sender, TimeNs t, const std::vector<std::uint8_t>& bytes) {
    for (std::size_t target = 0; target <= kLoops; ++target) {
      if (target == sender) continue;
      if (sender == 0 && t >= kBlackoutStart && t < kBlackoutEnd) {
        ++lost_gateway_frames;
        continue;
      }
      send_bytes(target, t + delay(t), Bytes::genuine, bytes);
      if (!hostile(t)) continue;
      if (hostility_.bernoulli(0.2)) {
        ++duplicates;
        send_bytes(target, t + delay(t), Bytes::genuine, bytes);
      }
      if (garbage_.bernoulli(0.1)) send_bytes(target, t + delay(t), Bytes::corrupted, corrupt(bytes));
      if (garbage_.bernoulli(0.05)) send_bytes(target, t + delay(t), Bytes::random, random_bytes());
    }
  }

  void send_bytes(std::size_t target, TimeNs at, Bytes kind, std::vector<std::uint8_t> bytes) {
    Pending pending;
    pending.kind = Pending::Kind::bytes;
    pending.target = target;
    pending.bytes_kind = kind;
    pending.bytes = std::move(bytes);
    schedule(at, std::move(pending));
  }

  // One bit flipped (CRC-16 detects every single-bit error) or the tail cut (the header's
  // length no longer fits).
  std::vector<std::uint8_t> corrupt(std::vector<std::uint8_t> bytes) {
    if (garbage_.bernoulli(0.5)) {
      const std::uint64_t bit = garbage_.below(bytes.size() * 8);
      bytes[bit / 8] = static_cast<std::uint8_t>(bytes[bit / 8] ^ (1U << (bit % 8)));
    } else {
      bytes.resize(garbage_.below(bytes.size()));
    }
    return bytes;
  }

  // 0..40 random bytes, half of them starting with the right version byte.
  std::vector<std::uint8_t> random_bytes() {
    std::vector<std::uint8_t> bytes(garbage_.below(41));
    for (std::uint8_t& byte : bytes) byte = static_cast<std::uint8_t>(garbage_.bits());
    if (!bytes.empty() && garbage_.bernoulli(0.5)) bytes[0] = wire_format_version;
    return bytes;
  }

  // A well-formed frame that no machine should act on, to the machine it names.
  void inject_forged(TimeNs t) {
    ++forged;
    const auto loop = static_cast<LoopId>(1 + hostility_.below(kLoops));
    const auto other = static_cast<LoopId>(1 + (loop % kLoops));
    const auto beyond = static_cast<LoopId>(kLoops + 1 + hostility_.below(3));
    Data fake;
    fake.update_sequence = 0xFFFF'FFF0U;
    fake.generation_step = 1'000'000;  // far in the future: a gateway that took it is stuck
    fake.state = {-12345.0};
    Frame frame;
    std::size_t target = 0;
    switch (hostility_.below(8)) {
      case 0:  // data of a loop beyond N, from that loop's address
        fake.loop_id = beyond;
        frame = Frame{MacHeader{7, node_address(beyond), gateway_address}, fake};
        break;
      case 1:  // data of a loop of the network, from a stranger
        fake.loop_id = loop;
        frame = Frame{MacHeader{7, kStranger, gateway_address}, fake};
        break;
      case 2:  // data of a loop, from another loop's node
        fake.loop_id = loop;
        frame = Frame{MacHeader{7, node_address(other), gateway_address}, fake};
        break;
      case 3:  // a poll from a stranger
        frame = Frame{MacHeader{7, kStranger, node_address(loop)}, Poll{loop}};
        target = loop;
        break;
      case 4:  // a poll of a loop beyond N, to everyone
        frame = Frame{MacHeader{7, gateway_address, broadcast_address}, Poll{beyond}};
        target = loop;
        break;
      case 5:  // an ACK from a stranger
        frame = Frame{MacHeader{7, kStranger, node_address(loop)}, Ack{loop, 1, 1'000'000}};
        target = loop;
        break;
      case 6:  // an ACK of another loop, to this loop's node
        frame = Frame{MacHeader{7, gateway_address, node_address(loop)}, Ack{other, 1, 1}};
        target = loop;
        break;
      default: {  // a beacon from a stranger that gives every slot to this loop
        Beacon beacon;
        beacon.frame_length_slots = 20;
        beacon.slot_duration_us = 3'000;
        beacon.slot_index = hostility_.below(1'000'000);
        beacon.schedule.assign(20, loop);
        frame = Frame{MacHeader{7, kStranger, broadcast_address}, std::move(beacon)};
        target = loop;
        break;
      }
    }
    send_bytes(target, t + delay(t), Bytes::forged, encode(frame));
  }

  ProtocolFactory factory_;
  ErrorModel model_;
  RandomStream hostility_;
  RandomStream garbage_;
  std::unique_ptr<GatewayMac> gateway_;
  std::vector<std::unique_ptr<NodeMac>> nodes_;
  std::map<std::pair<TimeNs, std::uint64_t>, Pending> events_;  // by time, then insertion
  std::uint64_t next_order_ = 0;
  static constexpr std::uint64_t kMaxCalls = 1'000'000;
  std::uint64_t calls_ = 0;
  std::vector<std::optional<TimeNs>> wakeup_;   // the wakeup fire_at_ was planned for
  std::vector<std::optional<TimeNs>> fire_at_;  // when the runtime calls handle_timer
  std::vector<std::map<std::uint32_t, Data>> handed_;       // per loop, by update_sequence
  std::vector<std::map<std::uint32_t, bool>> transmitted_;  // per loop, by update_sequence
};

std::vector<std::string> protocol_names() {
  std::vector<std::string> names;
  for (const ProtocolInfo& protocol : registered_protocols()) names.emplace_back(protocol.name);
  return names;
}

class HostileRuntime : public ::testing::TestWithParam<std::string> {};

TEST_P(HostileRuntime, MachinesKeepTheirContractAndTheNetworkRecovers) {
  HostileNetwork network(GetParam(), 13);
  network.run();
  EXPECT_TRUE(network.violations.empty())
      << network.violations.size() << " violations, first: " << network.violations.front();
  // What happened, in the test's XML record.
  RecordProperty("late_timers", std::to_string(network.late_timers));
  RecordProperty("early_timer_calls", std::to_string(network.early_timer_calls));
  RecordProperty("duplicates", std::to_string(network.duplicates));
  RecordProperty("forged", std::to_string(network.forged));
  RecordProperty("corrupted_rejected", std::to_string(network.corrupted_rejected));
  RecordProperty("random_rejected", std::to_string(network.random_rejected));
  RecordProperty("random_accepted", std::to_string(network.random_accepted));
  RecordProperty("lost_gateway_frames", std::to_string(network.lost_gateway_frames));
  RecordProperty("frozen_calls", std::to_string(network.frozen_calls));
  RecordProperty("deliveries", std::to_string(network.deliveries.size()));
  // The hostility happened.
  EXPECT_GT(network.forged, 10u);
  EXPECT_GT(network.duplicates, 0u);
  EXPECT_GT(network.corrupted_rejected, 0u);
  EXPECT_GT(network.random_rejected, 0u);
  EXPECT_GT(network.frozen_calls, 0u);
  // Progress: every loop's deliveries at most kProgressBound apart in the calm tail, from the
  // hostile phase's end to the run's; and during the hostile phase at most the blackout
  // longer (late timers cost slots, they must not silence a loop).
  const auto expect_progress = [&](TimeNs from, TimeNs to, DurationNs bound) {
    for (LoopId loop = 1; loop <= kLoops; ++loop) {
      TimeNs last = from;
      for (const Delivery& delivery : network.deliveries) {
        if (delivery.update.loop_id != loop || delivery.at < from || delivery.at >= to) continue;
        EXPECT_LE(delivery.at - last, bound) << "loop " << loop << " waited until "
                                             << delivery.at << " ns";
        last = delivery.at;
      }
      EXPECT_LE(to - last, bound) << "loop " << loop << " last delivered at " << last
                                  << " ns before " << to << " ns";
    }
  };
  expect_progress(kHostileEnd, kEnd, kProgressBound);
  expect_progress(kHostileStart, kHostileEnd, kProgressBound + (kBlackoutEnd - kBlackoutStart));
}

INSTANTIATE_TEST_SUITE_P(AllProtocols, HostileRuntime, ::testing::ValuesIn(protocol_names()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return param.param;
                         });

}  // namespace
}  // namespace ncsmac::mac
