// BeaconScheduleNode: sends only in the slots scheduled for its loop; through a lost beacon it
// follows eq. roundrobin (RR) or stays silent (MEF). Frames of 4 slots of 10 ms here.
#include "ncsmac/mac/beacon_schedule_node.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <vector>

namespace ncsmac::mac {
namespace {

constexpr DurationNs ms = kMillisecond;

Frame beacon_frame(std::uint64_t slot_index, Schedule schedule,
                   NodeAddress source = gateway_address) {
  Beacon b;
  b.frame_length_slots = 4;
  b.slot_duration_us = 10'000;
  b.slot_index = slot_index;
  b.schedule = schedule;
  return Frame{MacHeader{0, source, broadcast_address}, b};
}

Data update(LoopId loop, Step nu) {
  return Data{loop, static_cast<std::uint32_t>(nu), nu, {static_cast<double>(nu)}};
}

// The one data frame in `out`, checked against the fields every data frame must carry.
Data sent_data(const MacActions& out, LoopId loop, std::uint16_t sequence) {
  EXPECT_EQ(out.transmit.size(), 1u);
  const Frame& frame = out.transmit.at(0);
  EXPECT_EQ(frame.header, (MacHeader{sequence, node_address(loop), gateway_address}));
  return std::get<Data>(frame.payload);
}

// RR, N = 3, node of loop 3 (slots 2, 5, 8, 11, ... by eq. roundrobin). The beacon of the
// frame of slots 4..7 is lost; the node keeps counting and sends in slot 5 by eq. roundrobin;
// slot 8 is the next frame's first, which only its beacon decides:
//   time (ms)  0       15   20    45   50         80 81                  111
//   slot       0            2          5          8  (resync)            11
//   GW         B(0)                   (B(4) lost)    B(8) [3 1 2 3]
//   plant           ν=1        ν=4
//   node 3                  tx ν=1     tx ν=4        tx at once (slot 8)  next wakeup (slot 11)
TEST(BeaconScheduleNode, RoundRobinKeepsItsSlotsThroughALostBeacon) {
  BeaconScheduleNode node(3, BeaconScheduleNodeConfig{3});
  MacActions out;
  EXPECT_EQ(node.next_wakeup(), std::nullopt);  // no beacon yet
  node.handle_frame(0, beacon_frame(0, {1, 2, 3, 1}), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 20 * ms);
  node.handle_update(15 * ms, update(3, 1), out);
  node.handle_timer(20 * ms, out);
  EXPECT_EQ(sent_data(out, 3, 0), update(3, 1));
  EXPECT_EQ(node.next_wakeup(), 50 * ms);  // slot 5: beyond the frame, by eq. roundrobin

  out.clear();
  node.handle_update(45 * ms, update(3, 4), out);
  node.handle_timer(50 * ms, out);
  EXPECT_EQ(sent_data(out, 3, 1), update(3, 4));
  // Slot 8 is a frame's first and waits for its beacon, slot 11 its last (left unused without
  // that beacon, as the next test shows): slot 14 is the next by the count.
  EXPECT_EQ(node.next_wakeup(), 140 * ms);

  out.clear();
  node.handle_update(79 * ms, update(3, 7), out);
  node.handle_frame(81 * ms, beacon_frame(8, {3, 1, 2, 3}), out);
  EXPECT_EQ(sent_data(out, 3, 2), update(3, 7));  // slot 8 is the beacon's own: at once
  EXPECT_EQ(node.next_wakeup(), 111 * ms);         // slot 11 on the new grid
  EXPECT_EQ(node.stats().data_frames_sent, 3u);
}

// RR, N = 3, node of loop 2 (slots 1, 4, 7, 10, ...). Slot 4 is a frame's first and its beacon
// is lost; slot 7, the frame's last, is left unused: counting on without a beacon, the node's
// grid may lag the GW's, and a frame there could run into the beacon of slot 8. The next
// slot by the count, 10, is in the middle of a frame:
//   time (ms)  0       5    10    35   40         65   70     81           101
//   slot       0            1          4          7      8 (resync)   10
//   GW         B(0)                   B(4) lost          B(8) [3 1 2 3]
//   plant           ν=0        ν=3            ν=6
//   node 2                  tx ν=0     silent     unused              tx ν=6
TEST(BeaconScheduleNode, RoundRobinLeavesTheLastSlotBeforeAMissedBeaconUnused) {
  BeaconScheduleNode node(2, BeaconScheduleNodeConfig{3});
  MacActions out;
  node.handle_frame(0, beacon_frame(0, {1, 2, 3, 1}), out);
  node.handle_update(5 * ms, update(2, 0), out);
  node.handle_timer(10 * ms, out);
  EXPECT_EQ(sent_data(out, 2, 0), update(2, 0));
  EXPECT_EQ(node.next_wakeup(), 100 * ms);  // past slot 4 (a first) and slot 7 (a last)

  out.clear();
  node.handle_update(35 * ms, update(2, 3), out);
  node.handle_timer(40 * ms, out);  // a spurious call: early, nothing
  node.handle_update(65 * ms, update(2, 6), out);
  node.handle_timer(70 * ms, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 100 * ms);

  node.handle_frame(81 * ms, beacon_frame(8, {3, 1, 2, 3}), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 101 * ms);  // slot 10 on the new grid
  node.handle_timer(101 * ms, out);
  EXPECT_EQ(sent_data(out, 2, 1), update(2, 6));
  EXPECT_EQ(node.stats().data_frames_sent, 2u);
}

// The failure the rule above prevents, on a lagging grid. RR, N = 4, frames of 4 slots, node
// of loop 4. B(0) came 7 ms late (at 7 ms where the GW's slot 0 began at 0), so the node's slot
// 3 starts at 37 ms; the GW's B(4) is due at 40 ms and is lost to the node (it collides); the
// node's slot 7, the last before B(8), would start at 77 ms and its frame run into B(8) at
// 80 ms. It stays unused, so B(8) is heard and the node is back on the GW's grid:
//   time (ms)  7          37        40          77        80          110
//   node grid  slot 0     slot 3              slot 7
//   GW                              B(4) lost             B(8) [1 2 3 4]
//   node 4     B(0) late  tx                  unused      resync      tx (slot 11)
TEST(BeaconScheduleNode, RoundRobinComesBackFromALateBeaconWithinTwoFrames) {
  BeaconScheduleNode node(4, BeaconScheduleNodeConfig{4});
  MacActions out;
  node.handle_update(1 * ms, update(4, 0), out);
  node.handle_frame(7 * ms, beacon_frame(0, {1, 2, 3, 4}), out);
  EXPECT_EQ(node.next_wakeup(), 37 * ms);
  node.handle_timer(37 * ms, out);
  EXPECT_EQ(sent_data(out, 4, 0), update(4, 0));
  out.clear();
  node.handle_update(60 * ms, update(4, 6), out);
  EXPECT_NE(node.next_wakeup(), 77 * ms);  // slot 7 stays unused
  node.handle_frame(80 * ms, beacon_frame(8, {1, 2, 3, 4}), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 110 * ms);  // slot 11 on the GW's grid
  node.handle_timer(110 * ms, out);
  EXPECT_EQ(sent_data(out, 4, 1), update(4, 6));
}

// RR, the node's own count reaches its slot 4, a frame's first, before that frame's beacon: it
// sends only when the beacon says slot 4 is loop 2's, and once, a repeated beacon included.
//   time (ms)  35     40                   41
//   node 2     ν=3    slot 4 by its count: B(4) [2 3 1 2]: tx ν=3; B(4) again: nothing
//                     waits
TEST(BeaconScheduleNode, SendsInAFramesFirstSlotAtItsBeaconOnlyAndOnce) {
  BeaconScheduleNode node(2, BeaconScheduleNodeConfig{3});
  MacActions out;
  node.handle_frame(0, beacon_frame(0, {1, 2, 3, 1}), out);
  node.handle_update(35 * ms, update(2, 3), out);
  node.handle_timer(40 * ms, out);
  EXPECT_TRUE(out.empty());
  node.handle_frame(41 * ms, beacon_frame(4, {2, 3, 1, 2}), out);
  EXPECT_EQ(sent_data(out, 2, 0), update(2, 3));
  out.clear();
  node.handle_update(41 * ms + 500'000, update(2, 4), out);
  node.handle_timer(41 * ms + 500'000, out);
  node.handle_frame(42 * ms, beacon_frame(4, {2, 3, 1, 2}), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 72 * ms);  // slot 7 on the latest grid
}

// RR, N = 3, node of loop 2 (slots 1, 4, ...), a runtime late for slot 1: the sample at 15 ms
// leaves the due wakeup (10 ms) for the timer, which sends at 16 ms, inside slot 1; a spurious
// handle_timer at 20 ms (slot 2, not this loop's) is early and does nothing.
TEST(BeaconScheduleNode, ALateTimerStillSendsInItsSlotAndAnEarlyOneDoesNothing) {
  BeaconScheduleNode node(2, BeaconScheduleNodeConfig{3});
  MacActions out;
  node.handle_frame(0, beacon_frame(0, {1, 2, 3, 1}), out);
  node.handle_update(5 * ms, update(2, 0), out);
  EXPECT_EQ(node.next_wakeup(), 10 * ms);
  EXPECT_FALSE(node.handle_update(15 * ms, update(2, 1), out));
  EXPECT_EQ(node.next_wakeup(), 10 * ms);
  node.handle_timer(16 * ms, out);
  EXPECT_EQ(sent_data(out, 2, 0), update(2, 1));
  // Slot 10: slot 4, a frame's first, waits for B(4), and slot 7, that frame's last, is left
  // unused unless B(4) comes.
  EXPECT_EQ(node.next_wakeup(), 100 * ms);
  out.clear();
  node.handle_timer(20 * ms, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 100 * ms);
}

// MEF (no round-robin fallback), node of loop 2:
//   time (ms)  0      1                11        41  51   81                 111
//   slot              0                1         4   5    8 (resync)         11
//   GW                B(0) [2 2 0 1]             B(4) lost B(8) [1 1 1 2]
//   plant      ν=0           ν=1 at 5
//   node 2            tx ν=0           tx ν=1    silent   silent             wakeup
TEST(BeaconScheduleNode, MefStaysSilentWithoutTheFramesBeacon) {
  BeaconScheduleNode node(2);
  MacActions out;
  node.handle_update(0, update(2, 0), out);
  node.handle_frame(1 * ms, beacon_frame(0, {2, 2, no_loop, 1}), out);
  EXPECT_EQ(sent_data(out, 2, 0), update(2, 0));  // slot 0 is the beacon's own slot
  EXPECT_EQ(node.next_wakeup(), 11 * ms);

  out.clear();
  node.handle_update(5 * ms, update(2, 1), out);
  node.handle_timer(11 * ms, out);
  EXPECT_EQ(sent_data(out, 2, 1), update(2, 1));
  EXPECT_EQ(node.next_wakeup(), std::nullopt);  // nothing more for loop 2 in this frame

  out.clear();
  node.handle_update(35 * ms, update(2, 4), out);
  node.handle_timer(41 * ms, out);  // a runtime waking it anyway in the lost frame
  node.handle_timer(51 * ms, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), std::nullopt);

  node.handle_frame(81 * ms, beacon_frame(8, {1, 1, 1, 2}), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 111 * ms);
  node.handle_timer(111 * ms, out);
  EXPECT_EQ(sent_data(out, 2, 2), update(2, 4));
  EXPECT_EQ(node.next_wakeup(), std::nullopt);
}

// A node scheduled in a slot with nothing to send stays silent and waits for its next slot.
TEST(BeaconScheduleNode, EmptyBufferSendsNothing) {
  BeaconScheduleNode node(1);
  MacActions out;
  node.handle_frame(0, beacon_frame(0, {1, no_loop, 1, no_loop}), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(node.next_wakeup(), 20 * ms);
  node.handle_update(15 * ms, update(1, 1), out);
  node.handle_timer(20 * ms, out);
  EXPECT_EQ(sent_data(out, 1, 0), update(1, 1));
  out.clear();
  node.handle_timer(20 * ms, out);  // a repeated wake-up in the same slot
  EXPECT_TRUE(out.empty());
}

TEST(BeaconScheduleNode, IgnoresBeaconsNotFromTheGatewayAndOtherFrames) {
  BeaconScheduleNode node(1, BeaconScheduleNodeConfig{2});
  MacActions out;
  node.handle_update(0, update(1, 0), out);
  node.handle_frame(1 * ms, beacon_frame(0, {1, 2, 1, 2}, node_address(2)), out);
  node.handle_frame(1 * ms, Frame{MacHeader{0, gateway_address, node_address(1)}, Poll{1}}, out);
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(node.slot_clock().synchronised());
  EXPECT_EQ(node.next_wakeup(), std::nullopt);
}

TEST(BeaconScheduleNode, RejectsBadConfigs) {
  EXPECT_THROW(BeaconScheduleNode(0), std::invalid_argument);
  EXPECT_THROW(BeaconScheduleNode(4, BeaconScheduleNodeConfig{3}), std::invalid_argument);
  EXPECT_EQ(BeaconScheduleNode(3, BeaconScheduleNodeConfig{3}).loop(), 3);
}

// Counters, RR, node of loop 2, beacon B(0) [1 2 1 2] (slots of 10 ms):
//   time (ms)  0        1     2     10          15          20
//   GW         B(0)                             B(0) 0 µs   poll
//   plant               ν=0   ν=1
//   node 2                          tx ν=1      rejected    ignored
TEST(BeaconScheduleNode, CountsUpdatesFramesAndRejectsABeaconWithoutSlotDuration) {
  BeaconScheduleNode node(2, BeaconScheduleNodeConfig{2});
  MacActions out;
  node.handle_frame(0, beacon_frame(0, Schedule{1, 2, 1, 2}), out);
  node.handle_update(1 * ms, update(2, 0), out);
  node.handle_update(2 * ms, update(2, 1), out);  // replaces ν=0 unsent
  node.handle_timer(10 * ms, out);
  EXPECT_EQ(sent_data(out, 2, 0), update(2, 1));
  Frame broken = beacon_frame(4, Schedule{1, 2, 1, 2});
  std::get<Beacon>(broken.payload).slot_duration_us = 0;
  node.handle_frame(15 * ms, broken, out);
  node.handle_frame(20 * ms, Frame{MacHeader{0, gateway_address, node_address(2)}, Poll{2}}, out);
  MacStats expected;
  expected.updates_received = 2;
  expected.updates_dropped = 1;
  expected.data_frames_sent = 1;
  expected.frames_received = 3;
  expected.frames_rejected = 1;
  expected.frames_ignored = 1;
  EXPECT_EQ(node.stats(), expected);
}

// Twin nodes that took the same calls, each its own way, show the same: counters, wakeup,
// buffered update and the frames they asked for.
void expect_twins_agree(const BeaconScheduleNode& a, const BeaconScheduleNode& b,
                        const MacActions& out_a, const MacActions& out_b, const char* after) {
  SCOPED_TRACE(after);
  EXPECT_EQ(a.stats(), b.stats());
  EXPECT_EQ(a.next_wakeup(), b.next_wakeup());
  ASSERT_EQ(a.buffer().size(), b.buffer().size());
  if (!b.buffer().empty()) {
    EXPECT_EQ(a.buffer().front(), b.buffer().front());
  }
  EXPECT_EQ(out_a.transmit, out_b.transmit);
}

// handle_updates against handle_update called per sample (NodeMac's own handle_updates, which
// is exactly that), on twin nodes driven alike as the simulator's MAC pass drives one: runs of
// samples (of 1 to 7, cut where a call returned true) before every beacon and timer. Beacons
// every frame of 4 slots, some late (the grid moves), every fifth lost; samples at a phase of
// 3 ms every `period`: within a walk's slot, across it and past a due wakeup.
struct TwinRun {
  std::uint32_t runs = 0;
  std::uint32_t many_quiet = 0;   // runs of which more than one sample was quiet
  std::uint32_t cut_short = 0;    // runs ended by a call that returned true
};

TwinRun run_twins(BeaconScheduleNodeConfig config, DurationNs period, bool mef, LoopId loop = 2) {
  BeaconScheduleNode batched(loop, config);
  BeaconScheduleNode single(loop, config);
  MacActions out_batched;
  MacActions out_single;
  TwinRun seen;
  const auto expect_same = [&](const char* after) {
    expect_twins_agree(batched, single, out_batched, out_single, after);
  };
  const TimeNs phase = 3 * ms;
  const std::uint32_t run_lengths[] = {1, 3, 2, 7, 4};
  std::size_t run_index = 0;
  Step next_sample = 0;
  TimeNs last_call = 0;
  // The samples at phase + s·period before `bound` (at it too when `including`), in runs.
  const auto feed_before = [&](TimeNs bound, bool including) {
    for (;;) {
      const TimeNs first = phase + next_sample * period;
      if (first > bound || (first == bound && !including)) return;
      const Step last = (bound - phase - (including ? 0 : 1)) / period;
      const auto available = static_cast<std::uint32_t>(last - next_sample + 1);
      const std::uint32_t count = std::min(available, run_lengths[run_index++ % 5]);
      Data u_batched = update(loop, next_sample);
      Data u_single = u_batched;
      const std::uint32_t quiet = batched.handle_updates(first, period, count, u_batched, out_batched);
      const std::uint32_t quiet_single =
          single.NodeMac::handle_updates(first, period, count, u_single, out_single);
      EXPECT_EQ(quiet, quiet_single);
      EXPECT_EQ(u_batched, u_single);
      expect_same("a run of samples");
      ++seen.runs;
      if (quiet > 1) ++seen.many_quiet;
      if (quiet_single < count) ++seen.cut_short;
      next_sample += quiet_single < count ? quiet_single + 1 : count;
      last_call = phase + (next_sample - 1) * period;
    }
  };
  for (std::uint64_t k = 0; k < 30; ++k) {
    const TimeNs beacon_at = static_cast<TimeNs>(k) * 40 * ms + static_cast<TimeNs>(k % 3) * ms;
    while (const auto wake = single.next_wakeup()) {
      const TimeNs at = std::max(*wake, last_call);
      if (at >= beacon_at) break;
      feed_before(at, true);
      batched.handle_timer(at, out_batched);
      single.handle_timer(at, out_single);
      last_call = at;
      expect_same("a timer");
    }
    feed_before(beacon_at, false);
    if (k % 5 == 3) continue;  // lost
    const std::uint64_t slot = 4 * k;
    Schedule schedule;
    for (std::uint64_t i = 0; i < 4; ++i) {
      schedule.push_back(mef ? static_cast<LoopId>(k % 2 == 0 ? (i % 2 == 0 ? 2 : 1) : 1 + 2 * (i % 2))
                             : static_cast<LoopId>((slot + i) % 3 + 1));
    }
    batched.handle_frame(beacon_at, beacon_frame(slot, schedule), out_batched);
    single.handle_frame(beacon_at, beacon_frame(slot, schedule), out_single);
    last_call = beacon_at;
    expect_same("a beacon");
  }
  EXPECT_GT(out_single.transmit.size(), 5u);
  return seen;
}

TEST(BeaconScheduleNode, HandlesARunOfSamplesAsOneCallPerSample) {
  for (const DurationNs period : {7 * ms, 10 * ms, 25 * ms}) {
    SCOPED_TRACE(period);
    const TwinRun rr = run_twins(BeaconScheduleNodeConfig{3}, period, false);
    const TwinRun mef = run_twins(BeaconScheduleNodeConfig{0}, period, true);
    const TwinRun fcfs =
        run_twins(BeaconScheduleNodeConfig{3, QueueDiscipline::fcfs, 4}, period, false);
    // RR of 4 loops in frames of 4 slots: loop 1's slots by eq. roundrobin are frames' first
    // ones, so past the schedule its walk finds none and ends without a wakeup.
    const TwinRun rr_first = run_twins(BeaconScheduleNodeConfig{4}, period, false, 1);
    // Both ways out of a run are taken: many quiet samples at once (in every case), and a call
    // that moved the walk on in the middle of one (the walk that found no slot).
    for (const TwinRun& seen : {rr, mef, fcfs, rr_first}) EXPECT_GT(seen.many_quiet, 0u);
    EXPECT_GT(rr_first.cut_short, 0u);
  }
}

// NodeMac::unnamed_quiet_until, held against twins. Through a random history (beacons that
// name loop 3 or not, lost ones, jitter, samples, timers), node `handed` takes every beacon and
// node `skipped` is not handed those that do not name it when the next one arrives before their
// quiet time: it only counts them. A handed unnamed beacon asks for nothing, its wakeup is
// never before the quiet time, its samples ask for nothing; at the next beacon the twins are
// equal again (stats, wakeup, buffer, frames sent), and stay so.
TEST(BeaconScheduleNode, AnUnnamedBeaconIsSupersededByTheNext) {
  for (const std::size_t rr_loops : {0U, 7U}) {
    SCOPED_TRACE(rr_loops == 0 ? "MEF" : "RR");
    BeaconScheduleNode handed(3, BeaconScheduleNodeConfig{rr_loops});
    BeaconScheduleNode skipped(3, BeaconScheduleNodeConfig{rr_loops});
    MacActions out_handed, out_skipped;
    std::uint64_t random = 20261224;
    const auto draw = [&random](std::uint64_t below) {
      random = random * 6364136223846793005ULL + 1442695040888963407ULL;
      return (random >> 33) % below;
    };
    const auto expect_twins = [&](const char* after) {
      expect_twins_agree(handed, skipped, out_handed, out_skipped, after);
    };
    constexpr DurationNs period = 7 * ms;
    Step next_sample = 0;
    std::optional<TimeNs> quiet_until;  // while `skipped` is owed a beacon
    int superseded = 0, named_after = 0;
    for (std::uint64_t k = 0; k < 400; ++k) {
      const TimeNs beacon_at = static_cast<TimeNs>(k) * 40 * ms + static_cast<TimeNs>(draw(3'000'000));
      // Samples and timers up to the beacon, in time order.
      for (;;) {
        const TimeNs sample_at = next_sample * period;
        const std::optional<TimeNs> wake = quiet_until ? handed.next_wakeup() : skipped.next_wakeup();
        const bool timer_first = wake && *wake <= sample_at && *wake < beacon_at;
        if (!timer_first && sample_at >= beacon_at) break;
        if (timer_first) {
          ASSERT_FALSE(quiet_until) << "a wakeup before the quiet time";
          handed.handle_timer(*wake, out_handed);
          skipped.handle_timer(*wake, out_skipped);
          expect_twins("a timer");
          continue;
        }
        const std::optional<TimeNs> wake_before = handed.next_wakeup();
        const std::size_t sent_before = out_handed.transmit.size();
        handed.handle_update(sample_at, update(3, next_sample), out_handed);
        skipped.handle_update(sample_at, update(3, next_sample), out_skipped);
        ++next_sample;
        if (quiet_until) {
          EXPECT_EQ(handed.next_wakeup(), wake_before) << "a sample after an unnamed beacon";
          EXPECT_EQ(out_handed.transmit.size(), sent_before);
        } else {
          expect_twins("a sample");
        }
      }
      if (!quiet_until && draw(6) == 0) continue;  // lost by both
      Schedule schedule;
      for (int slot = 0; slot < 4; ++slot) schedule.push_back(static_cast<LoopId>(1 + draw(7)));
      const Frame beacon = beacon_frame(4 * k, schedule);
      const bool named = std::find(schedule.begin(), schedule.end(), LoopId{3}) != schedule.end();
      if (quiet_until) {  // the owed beacon superseded by this one
        ASSERT_LT(beacon_at, *quiet_until);
        skipped.count_superseded_frames(1);
        quiet_until.reset();
        named_after += named ? 1 : 0;
      }
      const std::size_t sent_before = out_handed.transmit.size();
      handed.handle_frame(beacon_at, beacon, out_handed);
      const std::optional<TimeNs> quiet = handed.unnamed_quiet_until(beacon_at, beacon);
      ASSERT_TRUE(quiet.has_value());
      EXPECT_GT(*quiet, beacon_at);
      // The next beacon comes within 40 ms ± 3 ms: before RR's quiet time (the slot after
      // the next frame's first, 50 ms on) and MEF's (none).
      if (!named && draw(4) != 0) {
        EXPECT_EQ(out_handed.transmit.size(), sent_before);
        if (const auto wake = handed.next_wakeup()) {
          EXPECT_GE(*wake, *quiet);
        }
        quiet_until = quiet;
        ++superseded;
        continue;
      }
      skipped.handle_frame(beacon_at, beacon, out_skipped);
      expect_twins("a beacon");
    }
    EXPECT_GT(superseded, 100);
    EXPECT_GT(named_after, 20);
    EXPECT_GT(out_handed.transmit.size(), 20u);
  }
}

TEST(BeaconScheduleNode, ARunOfSamplesKeepsTheTimeContract) {
  BeaconScheduleNode node(1, BeaconScheduleNodeConfig{2});
  MacActions out;
  node.handle_frame(10 * ms, beacon_frame(0, Schedule{1, 2, 1, 2}), out);
  Data u = update(1, 0);
  EXPECT_THROW(node.handle_updates(5 * ms, ms, 3, u, out), std::logic_error);
  EXPECT_EQ(node.stats().updates_received, 0u);
  EXPECT_EQ(node.handle_updates(11 * ms, ms, 0, u, out), 0u);
  EXPECT_EQ(node.stats().updates_received, 0u);
}

}  // namespace
}  // namespace ncsmac::mac
