// Medium: the packet-level channel model. Scenario tests drive time by hand (ns-3 style) and
// start with a timeline; statistical tests use fixed seeds and state their tolerance.
//
// Unless a test says otherwise: radio 0 is the gateway (GW), radios 1.. are nodes, every
// frame takes a fixed 1 ms on the air (fixed_airtime_ns), the preamble and the turnaround are
// 192 µs, capture needs 6 dB, every link is received at -60 dBm without loss.
#include "ncsmac/medium/medium.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace ncsmac::medium {

// gtest prints Reception by name.
void PrintTo(Reception r, std::ostream* os) {
  switch (r) {
    case Reception::received: *os << "received"; return;
    case Reception::half_duplex: *os << "half_duplex"; return;
    case Reception::collision: *os << "collision"; return;
    case Reception::link_loss: *os << "link_loss"; return;
  }
  *os << "Reception(" << static_cast<int>(r) << ")";
}

namespace {

constexpr RadioId kGw = 0;
constexpr TimeNs us(std::int64_t v) { return v * kMicrosecond; }
constexpr TimeNs ms(std::int64_t v) { return v * kMillisecond; }

MediumConfig one_ms_frames() {
  MediumConfig c;
  c.fixed_airtime_ns = ms(1);
  return c;
}

LinkModel at_power(double dbm) {
  LinkModel l;
  l.rx_power_dbm = dbm;
  return l;
}

// ---------------------------------------------------------------------------------------------
// Airtime

TEST(Airtime, PreamblePlusBitsOverTheBitRateRoundedUpToWholeNanoseconds) {
  const Medium m(MediumConfig{}, 2, 1);
  EXPECT_EQ(m.airtime(0), 192'000);
  EXPECT_EQ(m.airtime(1), 192'000 + 32'000);        // 32 µs per byte at 250 kbit/s
  EXPECT_EQ(m.airtime(39), 192'000 + 1'248'000);    // the GNU Radio MAC's data frame: 1.44 ms
  EXPECT_EQ(m.airtime(127), 192'000 + 4'064'000);   // the largest 802.15.4 PSDU

  MediumConfig odd;
  odd.bit_rate_bps = 300'000.0;
  odd.preamble_ns = 0;
  const Medium o(odd, 2, 1);
  EXPECT_EQ(o.airtime(1), 26'667);  // 8e9 / 3e5 = 26666.67 ns, rounded up
  EXPECT_EQ(o.airtime(3), 80'000);  // exact: no rounding up
}

TEST(Airtime, FixedAirtimeReplacesTheFormula) {
  MediumConfig c;
  c.fixed_airtime_ns = ms(3);
  const Medium m(c, 2, 1);
  EXPECT_EQ(m.airtime(0), ms(3));
  EXPECT_EQ(m.airtime(1000), ms(3));
}

TEST(Airtime, FrameEndsOneAirtimeAfterItsStart) {
  Medium m(MediumConfig{}, 2, 1);
  const TransmissionId id = m.begin(ms(5), 1, 39);
  EXPECT_EQ(m.end_time(id), ms(5) + 1'440'000);
  EXPECT_EQ(m.sender(id), 1);
}

// ---------------------------------------------------------------------------------------------
// Collisions and capture

//   time (ms)   0         1         2
//   node 1      [=== A ===)
//   node 2                [=== B ===)      B starts as A ends: [start, end) do not overlap
//   GW, node 3  receive A and B
TEST(Collision, BackToBackFramesDoNotOverlap) {
  Medium m(one_ms_frames(), 4, 1);
  const TransmissionId a = m.begin(ms(0), 1, 20);
  const TransmissionId b = m.begin(ms(1), 2, 20);
  EXPECT_EQ(m.outcome(a, kGw), Reception::received);
  EXPECT_EQ(m.outcome(b, kGw), Reception::received);
  EXPECT_EQ(m.outcome(a, 3), Reception::received);
  EXPECT_EQ(m.outcome(b, 3), Reception::received);
  EXPECT_EQ(m.outcome(a, 2), Reception::received);  // node 2 starts sending only at A's end
}

//   time (ms)   0    0.5    1    1.5
//   node 1      [=== A ===)               -60 dBm at the GW
//   node 2           [=== B ===)          -60 dBm at the GW
//   GW          both lost (equal power)
TEST(Collision, EqualPowerOverlapLosesBoth) {
  Medium m(one_ms_frames(), 4, 1);
  const TransmissionId a = m.begin(ms(0), 1, 20);
  const TransmissionId b = m.begin(us(500), 2, 20);
  EXPECT_EQ(m.outcome(a, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(b, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(a, 3), Reception::collision);
  EXPECT_EQ(m.outcome(b, 3), Reception::collision);
}

// The capture scenarios: node 1 is "strong" at the GW, node 2 "weak" at -60 dBm.
Medium capture_medium(double strong_dbm, bool capture_enabled = true) {
  MediumConfig c = one_ms_frames();
  c.capture_enabled = capture_enabled;
  Medium m(c, 4, 1);
  m.set_link(1, kGw, at_power(strong_dbm));
  m.set_link(2, kGw, at_power(-60.0));
  return m;
}

//   time (ms)   0    0.5    1    1.5
//   node 1      [=== S ===)               -54 dBm at the GW (6 dB stronger)
//   node 2           [=== W ===)          -60 dBm
//   GW          S captured, W lost;  node 3 (equal powers there): both lost
TEST(Capture, StrongerBySixDbStartingFirstCaptures) {
  Medium m = capture_medium(-54.0);
  const TransmissionId s = m.begin(ms(0), 1, 20);
  const TransmissionId w = m.begin(us(500), 2, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::received);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(s, 3), Reception::collision);  // capture is decided per receiver
  EXPECT_EQ(m.outcome(w, 3), Reception::collision);
}

//   time (µs)   0   100  192                1000  1100
//   node 2      [pre|==== W ================)          -60 dBm
//   node 1          [pre|===== S ==================)   -54 dBm, starts inside W's preamble
//   GW          S captured, W lost
TEST(Capture, StrongerStartingWithinThePreambleCaptures) {
  Medium m = capture_medium(-54.0);
  const TransmissionId w = m.begin(us(0), 2, 20);
  const TransmissionId s = m.begin(us(100), 1, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::received);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (µs)   0         192               1000  1192
//   node 2      [pre======|==== W ==========)            -60 dBm
//   node 1                [pre|==== S ==========)        -54 dBm, starts as W's preamble ends
//   GW          S captured (start ≤ other.start + preamble), W lost
TEST(Capture, StrongerStartingExactlyAtThePreamblesEndCaptures) {
  Medium m = capture_medium(-54.0);
  const TransmissionId w = m.begin(us(0), 2, 20);
  const TransmissionId s = m.begin(us(192), 1, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::received);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (µs)   0         192 193           1000  1193
//   node 2      [pre======|==== W ==========)            -60 dBm, its receiver is locked on W
//   node 1                    [==== S ==========)        -54 dBm, 1 ns after W's preamble
//   GW          both lost
TEST(Capture, StrongerStartingAfterThePreambleLosesBoth) {
  Medium m = capture_medium(-54.0);
  const TransmissionId w = m.begin(us(0), 2, 20);
  const TransmissionId s = m.begin(us(192) + 1, 1, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (ms)   0    0.5    1    1.5
//   node 1      [=== S ===)               -54.1 dBm at the GW: only 5.9 dB stronger
//   node 2           [=== W ===)          -60 dBm
//   GW          both lost
TEST(Capture, StrongerByFivePointNineDbLosesBoth) {
  Medium m = capture_medium(-54.1);
  const TransmissionId s = m.begin(ms(0), 1, 20);
  const TransmissionId w = m.begin(us(500), 2, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

// A margin of exactly 6 dB written in decimals (-53.7 vs -59.7 dBm is 5.999999999999996 in
// binary floating point) still captures.
TEST(Capture, ExactlySixDbInDecimalsCaptures) {
  Medium m(one_ms_frames(), 4, 1);
  m.set_link(1, kGw, at_power(-53.7));
  m.set_link(2, kGw, at_power(-59.7));
  const TransmissionId s = m.begin(ms(0), 1, 20);
  const TransmissionId w = m.begin(us(500), 2, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::received);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (ms)   0    0.5    1    1.5
//   node 1      [=== S ===)               -40 dBm at the GW: 20 dB stronger
//   node 2           [=== W ===)          -60 dBm
//   GW          capture disabled: both lost
TEST(Capture, DisabledLosesBoth) {
  Medium m = capture_medium(-40.0, /*capture_enabled=*/false);
  const TransmissionId s = m.begin(ms(0), 1, 20);
  const TransmissionId w = m.begin(us(500), 2, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (ms)   0   0.1       0.5       1.0 1.1       1.5
//   node 1      [====== A =======)                          -50 dBm at the GW
//   node 2          [====== B =======)                      -60 dBm
//   node 3                    [====== C =======)            -60 dBm (overlaps A and B)
//   GW          A captures (10 dB above both, first to start); B and C lost
TEST(Capture, ThreeFramePileUpTheStrongestFirstCaptures) {
  Medium m(one_ms_frames(), 4, 1);
  m.set_link(1, kGw, at_power(-50.0));
  const TransmissionId a = m.begin(us(0), 1, 20);
  const TransmissionId b = m.begin(us(100), 2, 20);
  const TransmissionId c = m.begin(us(500), 3, 20);
  EXPECT_EQ(m.outcome(a, kGw), Reception::received);
  EXPECT_EQ(m.outcome(b, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(c, kGw), Reception::collision);
}

//   time (ms)   0   0.1       0.5       1.0 1.1       1.5
//   node 1      [====== A =======)                          -50 dBm
//   node 2          [====== B =======)                      -60 dBm
//   node 3                    [====== C =======)            -50 dBm: as strong as A
//   GW          all three lost: A is not 6 dB above C
TEST(Capture, ThreeFramePileUpCaptureNeedsTheMarginOverEveryOverlap) {
  Medium m(one_ms_frames(), 4, 1);
  m.set_link(1, kGw, at_power(-50.0));
  m.set_link(3, kGw, at_power(-50.0));
  const TransmissionId a = m.begin(us(0), 1, 20);
  const TransmissionId b = m.begin(us(100), 2, 20);
  const TransmissionId c = m.begin(us(500), 3, 20);
  EXPECT_EQ(m.outcome(a, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(b, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(c, kGw), Reception::collision);
}

//   time (ms)   0         0.4  0.5     1.0  1.4 1.5
//   node 2      [====== C ======)                        -60 dBm
//   node 3                [====== B ======)              -60 dBm
//   node 1                     [====== A ======)         -50 dBm: inside B's preamble
//   GW          all lost: A starts after C's preamble (0.192 ms), so C's receiver lock wins
TEST(Capture, ThreeFramePileUpStartWithinEveryPreamble) {
  Medium m(one_ms_frames(), 4, 1);
  m.set_link(1, kGw, at_power(-50.0));
  const TransmissionId c = m.begin(us(0), 2, 20);
  const TransmissionId b = m.begin(us(400), 3, 20);
  const TransmissionId a = m.begin(us(500), 1, 20);
  EXPECT_EQ(m.outcome(a, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(b, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(c, kGw), Reception::collision);
}

// The capture window (capture_window_ns): the GMSK stack's receiver locks on a frame's access
// code once its 4-byte preamble is over, so a stronger frame captures only if it starts within
// that window, not within the whole PHY overhead (docs/calibration.md). Here: preamble 192 µs
// (the overhead), window 128 µs, threshold 10 dB, as the gmsk preset sets them.
Medium window_medium(double strong_dbm) {
  MediumConfig c = one_ms_frames();
  c.capture_threshold_db = 10.0;
  c.capture_window_ns = us(128);
  Medium m(c, 4, 1);
  m.set_link(1, kGw, at_power(strong_dbm));
  m.set_link(2, kGw, at_power(-60.0));
  return m;
}

//   time (µs)   0     100  128                1000  1100
//   node 2      [win==|====|==== W ===========)           -60 dBm
//   node 1            [==== S ======================)     -50 dBm, starts inside W's window
//   GW          S captured, W lost
TEST(CaptureWindow, StrongerStartingInsideTheWindowCaptures) {
  Medium m = window_medium(-50.0);
  const TransmissionId w = m.begin(us(0), 2, 20);
  const TransmissionId s = m.begin(us(100), 1, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::received);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (µs)   0          128               1000  1128
//   node 2      [win=======|==== W ==========)            -60 dBm
//   node 1                 [==== S ==========)            -50 dBm, as W's window ends
//   GW          S captured (start ≤ other.start + window), W lost
TEST(CaptureWindow, StrongerStartingExactlyAtTheWindowsEndCaptures) {
  Medium m = window_medium(-50.0);
  const TransmissionId w = m.begin(us(0), 2, 20);
  const TransmissionId s = m.begin(us(128), 1, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::received);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (µs)   0          128 150  192       1000  1150
//   node 2      [win=======|===|====|== W ====)            -60 dBm
//   node 1                     [==== S ===========)        -50 dBm: after the window, inside
//                                                          the 192 µs preamble
//   GW          both lost (the preamble alone would have let S capture)
TEST(CaptureWindow, StrongerStartingAfterTheWindowButInsideThePreambleLosesBoth) {
  Medium m = window_medium(-50.0);
  const TransmissionId w = m.begin(us(0), 2, 20);
  const TransmissionId s = m.begin(us(150), 1, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (µs)   0    100                1000  1100
//   node 2      [====|==== W ===========)            -60 dBm
//   node 1           [==== S ================)       -50.1 dBm: 9.9 dB, below the 10 dB
//   GW          both lost, though S starts inside the window
TEST(CaptureWindow, MarginBelowTheThresholdInsideTheWindowLosesBoth) {
  Medium m = window_medium(-50.1);
  const TransmissionId w = m.begin(us(0), 2, 20);
  const TransmissionId s = m.begin(us(100), 1, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::collision);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

//   time (ms)   0    0.5    1    1.5
//   node 1      [=== S ===)               -50 dBm at the GW (10 dB stronger), first
//   node 2           [=== W ===)          -60 dBm
//   GW          S captured: the window concerns only a later start; W lost
TEST(CaptureWindow, StrongerStartingFirstCapturesAtTheThreshold) {
  Medium m = window_medium(-50.0);
  const TransmissionId s = m.begin(ms(0), 1, 20);
  const TransmissionId w = m.begin(us(500), 2, 20);
  EXPECT_EQ(m.outcome(s, kGw), Reception::received);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
}

// Without capture_window_ns the window is the preamble (the lab preset's rule, unchanged); a
// zero window lets only a frame that starts first (or together) capture.
TEST(CaptureWindow, DefaultsToThePreambleAndZeroMeansStartFirst) {
  EXPECT_EQ(Medium(one_ms_frames(), 2, 1).capture_window(), us(192));
  MediumConfig c = one_ms_frames();
  c.capture_window_ns = 0;
  Medium m(c, 4, 1);
  m.set_link(1, kGw, at_power(-50.0));
  const TransmissionId w = m.begin(us(0), 2, 20);
  const TransmissionId s = m.begin(us(0), 1, 20);  // together: inside a zero window
  EXPECT_EQ(m.outcome(s, kGw), Reception::received);
  EXPECT_EQ(m.outcome(w, kGw), Reception::collision);
  Medium late(c, 4, 1);
  late.set_link(1, kGw, at_power(-50.0));
  const TransmissionId w2 = late.begin(us(0), 2, 20);
  const TransmissionId s2 = late.begin(1, 1, 20);  // 1 ns later: outside
  EXPECT_EQ(late.outcome(s2, kGw), Reception::collision);
  EXPECT_EQ(late.outcome(w2, kGw), Reception::collision);
}

TEST(CaptureWindow, NegativeIsRejected) {
  MediumConfig c = one_ms_frames();
  c.capture_window_ns = -1;
  EXPECT_THROW(Medium(c, 2, 1), std::invalid_argument);
}
// ---------------------------------------------------------------------------------------------
// Half-duplex radios

//   time (ms)   0    0.5    1    1.5
//   node 1      [=== A ===)
//   node 2           [=== B ===)       node 2 starts while A is on the air
//   node 1 misses B, node 2 misses A (each was transmitting); a sender never receives its own
TEST(HalfDuplex, AReceiverThatTransmitsDuringTheFrameMissesIt) {
  Medium m(one_ms_frames(), 4, 1);
  const TransmissionId a = m.begin(ms(0), 1, 20);
  const TransmissionId b = m.begin(us(500), 2, 20);
  EXPECT_EQ(m.outcome(a, 2), Reception::half_duplex);
  EXPECT_EQ(m.outcome(b, 1), Reception::half_duplex);
  EXPECT_EQ(m.outcome(a, 1), Reception::half_duplex);
  EXPECT_EQ(m.outcome(b, 2), Reception::half_duplex);
  EXPECT_EQ(m.outcome(a, kGw), Reception::collision);
}

//   time (µs)   0       1000 1100     2100  2292    3292  3484    4484
//   node 1      [== A ==)                   [== D ==)
//   GW                       [== K1 ==)                   [== K2 ==)
//   node 1 misses K1: its own A ended only 100 µs (< 192 µs turnaround) before K1 started.
//   GW receives D: its own K1 ended exactly 192 µs before D started. node 1 receives K2.
TEST(HalfDuplex, TheTurnaroundAfterTransmittingIsDeaf) {
  Medium m(one_ms_frames(), 4, 1);
  const TransmissionId a = m.begin(us(0), 1, 20);
  const TransmissionId k1 = m.begin(us(1100), kGw, 20);
  const TransmissionId d = m.begin(us(2292), 1, 20);
  const TransmissionId k2 = m.begin(us(3484), kGw, 20);
  EXPECT_EQ(m.outcome(a, kGw), Reception::received);
  EXPECT_EQ(m.outcome(k1, 1), Reception::half_duplex);
  EXPECT_EQ(m.outcome(k1, 2), Reception::received);
  EXPECT_EQ(m.outcome(d, kGw), Reception::received);
  EXPECT_EQ(m.outcome(k2, 1), Reception::received);
}

//   time (µs)   0       1000   1191     2191
//   node 1      [== A ==)
//   GW                         [== K ==)        starts 191 µs after A: 1 ns too early
TEST(HalfDuplex, TurnaroundBoundaryIsOneNanosecond) {
  Medium m(one_ms_frames(), 4, 1);
  m.begin(us(0), 1, 20);
  const TransmissionId early = m.begin(us(1192) - 1, kGw, 20);
  EXPECT_EQ(m.outcome(early, 1), Reception::half_duplex);
  EXPECT_EQ(m.outcome(early, 2), Reception::received);
}

// Half-duplex wins over collision and link loss: it is what the radio itself knows.
TEST(HalfDuplex, TakesPrecedenceOverCollisionAndLoss) {
  MediumConfig c = one_ms_frames();
  c.default_link.loss_probability = 1.0;
  Medium m(c, 4, 1);
  const TransmissionId a = m.begin(ms(0), 1, 20);
  const TransmissionId b = m.begin(us(100), 2, 20);
  const TransmissionId e = m.begin(ms(3), 3, 20);
  EXPECT_EQ(m.outcome(a, 2), Reception::half_duplex);
  EXPECT_EQ(m.outcome(a, 3), Reception::collision);
  EXPECT_EQ(m.outcome(e, kGw), Reception::link_loss);
  EXPECT_EQ(m.outcome(b, kGw), Reception::collision);
}

TEST(HalfDuplex, BusyUntilAndTransmitting) {
  Medium m(one_ms_frames(), 4, 1);
  EXPECT_EQ(m.busy_until(1), std::nullopt);
  EXPECT_FALSE(m.transmitting(1, 0));
  m.begin(ms(0), 1, 20);
  m.begin(ms(2), 2, 20);
  m.begin(ms(3), 1, 20);
  EXPECT_EQ(m.busy_until(1), ms(4));
  EXPECT_EQ(m.busy_until(2), ms(3));
  EXPECT_EQ(m.busy_until(3), std::nullopt);
  EXPECT_TRUE(m.transmitting(1, 0));
  EXPECT_TRUE(m.transmitting(1, ms(1) - 1));
  EXPECT_FALSE(m.transmitting(1, ms(1)));
  EXPECT_FALSE(m.transmitting(1, ms(2)));
  EXPECT_TRUE(m.transmitting(1, ms(3)));
  EXPECT_FALSE(m.transmitting(1, ms(4)));
  EXPECT_TRUE(m.transmitting(2, us(2500)));
  EXPECT_FALSE(m.transmitting(3, us(2500)));
  EXPECT_FALSE(m.transmitting(1, -1));
}

// ---------------------------------------------------------------------------------------------
// Contract

TEST(Contract, BeginRejectsOutOfOrderStartsUnknownSendersAndBusyRadios) {
  Medium m(one_ms_frames(), 3, 1);
  m.begin(ms(2), 1, 20);
  EXPECT_THROW(m.begin(ms(1), 2, 20), std::logic_error);  // decreasing start
  EXPECT_THROW(m.begin(ms(3), 3, 20), std::out_of_range);  // sender ≥ radio_count
  EXPECT_THROW(m.begin(us(2500), 1, 20), std::logic_error);  // node 1 is on the air until 3 ms
  EXPECT_NO_THROW(m.begin(ms(2), 2, 20));  // equal starts are fine
  EXPECT_NO_THROW(m.begin(ms(3), 1, 20));  // back to back on one radio is fine
}

// Once an outcome is asked, no frame may start before that frame's end: the answer is final.
TEST(Contract, NoFrameMayStartBeforeTheEndOfAnAskedFrame) {
  Medium m(one_ms_frames(), 3, 1);
  const TransmissionId a = m.begin(ms(0), 1, 20);
  EXPECT_EQ(m.outcome(a, kGw), Reception::received);
  EXPECT_THROW(m.begin(us(500), 2, 20), std::logic_error);
  EXPECT_NO_THROW(m.begin(ms(1), 2, 20));
}

TEST(Contract, OutcomeOfUnknownIdsAndReceiversThrows) {
  Medium m(one_ms_frames(), 3, 1);
  EXPECT_THROW((void)m.outcome(0, kGw), std::out_of_range);
  const TransmissionId a = m.begin(ms(0), 1, 20);
  EXPECT_THROW((void)m.outcome(a + 1, kGw), std::out_of_range);
  EXPECT_THROW((void)m.outcome(a, 3), std::out_of_range);
  EXPECT_THROW((void)m.end_time(a + 1), std::out_of_range);
}

TEST(Contract, LinksAreValidatedAndFixedOnceAFrameHasBegun) {
  Medium m(one_ms_frames(), 3, 1);
  LinkModel bad;
  bad.loss_probability = 1.5;
  EXPECT_THROW(m.set_link(1, kGw, bad), std::invalid_argument);
  LinkModel bad_ge;
  bad_ge.gilbert_elliott = GilbertElliott{0.0, 0.1, 0.0, 1.0};
  EXPECT_THROW(m.set_link(1, kGw, bad_ge), std::invalid_argument);
  EXPECT_THROW(m.set_link(3, kGw, LinkModel{}), std::out_of_range);
  m.set_link(1, kGw, at_power(-42.0));
  EXPECT_EQ(m.link(1, kGw).rx_power_dbm, -42.0);
  EXPECT_EQ(m.link(kGw, 1).rx_power_dbm, -60.0);  // links are directional
  m.begin(0, 1, 20);
  EXPECT_THROW(m.set_link(2, kGw, LinkModel{}), std::logic_error);
}

TEST(Contract, ConfigurationIsValidated) {
  MediumConfig c;
  c.bit_rate_bps = 0.0;
  EXPECT_THROW(Medium(c, 2, 1), std::invalid_argument);
  c = MediumConfig{};
  c.fixed_airtime_ns = 0;
  EXPECT_THROW(Medium(c, 2, 1), std::invalid_argument);
  c = MediumConfig{};
  c.preamble_ns = -1;
  EXPECT_THROW(Medium(c, 2, 1), std::invalid_argument);
  EXPECT_THROW(Medium(MediumConfig{}, 0, 1), std::invalid_argument);
  EXPECT_THROW(Medium(MediumConfig{}, std::size_t{1} << 32, 1), std::invalid_argument);
  EXPECT_NO_THROW(Medium(MediumConfig{}, 100'001, 1));  // 10^5 loops and their gateway
}

// ---------------------------------------------------------------------------------------------
// Link loss

// Frames 2 ms apart (no overlaps), every link loses with p = 0.1. Over n = 100000 frames the
// loss fraction's standard error is sqrt(p(1−p)/n) = 0.000949; we allow 5 of them (0.0047).
// The links 1→GW and 1→2 draw independently: both lose a frame with p² = 0.01, standard error
// sqrt(0.01·0.99/n) = 0.000315, 5 of them 0.0016.
TEST(LinkLoss, IndependentLossMatchesItsProbability) {
  constexpr int kFrames = 100'000;
  constexpr double kP = 0.1;
  MediumConfig c = one_ms_frames();
  c.default_link.loss_probability = kP;
  Medium m(c, 3, 2024);
  int lost_gw = 0;
  int lost_both = 0;
  for (int k = 0; k < kFrames; ++k) {
    const TransmissionId id = m.begin(ms(2) * k, 1, 20);
    const bool gw = m.outcome(id, kGw) == Reception::link_loss;
    const bool node = m.outcome(id, 2) == Reception::link_loss;
    lost_gw += gw ? 1 : 0;
    lost_both += (gw && node) ? 1 : 0;
    m.forget_before(ms(2) * k);
  }
  const double n = kFrames;
  EXPECT_NEAR(lost_gw / n, kP, 5.0 * std::sqrt(kP * (1 - kP) / n));
  EXPECT_NEAR(lost_both / n, kP * kP, 5.0 * std::sqrt(kP * kP * (1 - kP * kP) / n));
}

// A link override applies to that direction only; seeds and repetitions separate draws.
TEST(LinkLoss, PerLinkOverridesAndSeparateRepetitions) {
  MediumConfig c = one_ms_frames();
  c.default_link.loss_probability = 0.5;
  const auto pattern = [&c](std::uint64_t seed, std::uint64_t repetition) {
    Medium m(c, 3, seed, repetition);
    LinkModel perfect;
    perfect.loss_probability = 0.0;
    m.set_link(1, kGw, perfect);
    std::vector<Reception> out;
    for (int k = 0; k < 64; ++k) {
      const TransmissionId up = m.begin(ms(4) * k, 1, 20);
      const TransmissionId down = m.begin(ms(4) * k + ms(2), kGw, 20);
      EXPECT_EQ(m.outcome(up, kGw), Reception::received);
      out.push_back(m.outcome(down, 1));
    }
    return out;
  };
  const auto base = pattern(7, 0);
  EXPECT_EQ(pattern(7, 0), base);
  EXPECT_NE(pattern(7, 1), base);
  EXPECT_NE(pattern(8, 0), base);
  EXPECT_GT(std::count(base.begin(), base.end(), Reception::link_loss), 10);
  EXPECT_GT(std::count(base.begin(), base.end(), Reception::received), 10);
}

// ---------------------------------------------------------------------------------------------
// Gilbert–Elliott

// Closed form of the two-state continuous-time chain with rates a = 1/mean_good (good → bad)
// and b = 1/mean_bad: π_bad = a/(a+b), P(bad at t+Δ | bad at t) = π_bad + π_good·e^{−(a+b)Δ},
// P(bad at t+Δ | good at t) = π_bad·(1 − e^{−(a+b)Δ}).
struct ChainFacts {
  double pi_bad, p_bb, p_gb;
};
ChainFacts chain_facts(const GilbertElliott& ge, double delta_s) {
  const double a = 1.0 / ge.mean_good_s;
  const double b = 1.0 / ge.mean_bad_s;
  const double pi_bad = a / (a + b);
  const double decay = std::exp(-(a + b) * delta_s);
  return {pi_bad, pi_bad + (1 - pi_bad) * decay, pi_bad * (1 - decay)};
}

// Frames every `period` on the link 1 → GW; returns each frame's loss.
std::vector<bool> gilbert_elliott_losses(const GilbertElliott& ge, DurationNs period, int frames,
                                         std::uint64_t seed) {
  Medium m(one_ms_frames(), 2, seed);
  LinkModel link;
  link.gilbert_elliott = ge;
  m.set_link(1, kGw, link);
  std::vector<bool> lost;
  lost.reserve(static_cast<std::size_t>(frames));
  for (int k = 0; k < frames; ++k) {
    const TransmissionId id = m.begin(period * k, 1, 20);
    const Reception r = m.outcome(id, kGw);
    EXPECT_TRUE(r == Reception::received || r == Reception::link_loss);
    lost.push_back(r == Reception::link_loss);
    m.forget_before(period * k);
  }
  return lost;
}

// mean_good 0.5 s, mean_bad 0.1 s, loss 0.01 / 0.8, a frame every 10 ms for 2000 s.
// Long-run loss: π_bad·0.8 + π_good·0.01 = 0.8/6 + 0.05/6 = 0.14167. Its spread comes mostly
// from the chain: the fraction of time spent bad over T = 2000 s has variance
// 2·π_bad·π_good / ((a+b)·T) = 1.16e-5 (sd 0.0034), times (0.8 − 0.01) gives sd 0.0027, plus
// the Bernoulli part sqrt(0.14·0.86/200000) = 0.0008: sd ≈ 0.0028. Tolerance 0.015 (> 5 sd).
// Burstiness: P(loss | previous lost) = Σ π_s l_s P_ss'(10 ms) l_s' / P(loss) = 0.684 against
// P(loss) = 0.142; estimated from ~28000 pairs in ~3300 bad sojourns. Measured over seeds
// 1..10: loss sd 0.003, conditional sd 0.004 (mean 0.685); tolerance 0.02 for the latter.
TEST(GilbertElliottLink, LongRunLossAndBurstiness) {
  const GilbertElliott ge{0.5, 0.1, 0.01, 0.8};
  const std::vector<bool> lost = gilbert_elliott_losses(ge, ms(10), 200'000, 11);
  const ChainFacts f = chain_facts(ge, 0.010);
  const double l_bad = ge.loss_bad;
  const double l_good = ge.loss_good;
  const double expected = f.pi_bad * l_bad + (1 - f.pi_bad) * l_good;
  const double both = f.pi_bad * l_bad * (f.p_bb * l_bad + (1 - f.p_bb) * l_good) +
                      (1 - f.pi_bad) * l_good * (f.p_gb * l_bad + (1 - f.p_gb) * l_good);
  const double expected_conditional = both / expected;

  const double n = static_cast<double>(lost.size());
  const double lost_count = static_cast<double>(std::count(lost.begin(), lost.end(), true));
  double pairs = 0;
  double pairs_lost = 0;
  for (std::size_t k = 1; k < lost.size(); ++k) {
    if (!lost[k - 1]) continue;
    pairs += 1;
    pairs_lost += lost[k] ? 1 : 0;
  }
  const double loss = lost_count / n;
  const double conditional = pairs_lost / pairs;
  EXPECT_NEAR(expected, 0.14167, 1e-4);
  EXPECT_NEAR(loss, expected, 0.015);
  EXPECT_NEAR(conditional, expected_conditional, 0.02);
  EXPECT_GT(conditional, loss + 0.3);  // bursty: a loss makes the next one far more likely
}

// With loss_good = 0 and loss_bad = 1 the state is visible. Frames every 50 ms, mean sojourns
// 0.2 s each (π_bad = 0.5, a + b = 10/s): P(bad | bad) = 0.5 + 0.5·e^{−0.5} = 0.8033 and
// P(bad | good) = 0.1967. 100000 frames give ~50000 pairs of each kind; the binomial sd is
// 0.0018 (measured over seeds 1..10: 0.0016 for both, 0.004 for the fraction of bad frames):
// tolerance 0.008 for the transitions (5 sd), 0.02 for π_bad.
TEST(GilbertElliottLink, TransitionsMatchTheContinuousTimeChain) {
  const GilbertElliott ge{0.2, 0.2, 0.0, 1.0};
  const std::vector<bool> bad = gilbert_elliott_losses(ge, ms(50), 100'000, 5);
  const ChainFacts f = chain_facts(ge, 0.050);
  double from_bad = 0, bad_bad = 0, from_good = 0, good_bad = 0;
  for (std::size_t k = 1; k < bad.size(); ++k) {
    (bad[k - 1] ? from_bad : from_good) += 1;
    (bad[k - 1] ? bad_bad : good_bad) += bad[k] ? 1 : 0;
  }
  EXPECT_NEAR(f.p_bb, 0.8033, 1e-4);
  EXPECT_NEAR(bad_bad / from_bad, f.p_bb, 0.008);
  EXPECT_NEAR(good_bad / from_good, f.p_gb, 0.008);
  EXPECT_NEAR(from_bad / (from_bad + from_good), f.pi_bad, 0.02);
}

// Two Gilbert–Elliott links from one sender (1 → GW, 1 → 2) have independent paths: with the
// state visible (loss 0 / 1, π_bad = 0.5), both are bad for a frame with probability
// π_bad² = 0.25. Frames every 50 ms for 5000 s; the fraction's sd is about 0.004 (the
// single-link π_bad sd measured above), tolerance 0.02. loss_probability is ignored.
TEST(GilbertElliottLink, EveryLinkHasItsOwnPath) {
  MediumConfig c = one_ms_frames();
  c.default_link.loss_probability = 1.0;  // ignored: the link is Gilbert–Elliott
  c.default_link.gilbert_elliott = GilbertElliott{0.2, 0.2, 0.0, 1.0};
  Medium m(c, 3, 8);
  constexpr int kFrames = 100'000;
  double both = 0, gw = 0, node = 0;
  for (int k = 0; k < kFrames; ++k) {
    const TransmissionId id = m.begin(ms(50) * k, 1, 20);
    const bool a = m.outcome(id, kGw) == Reception::link_loss;
    const bool b = m.outcome(id, 2) == Reception::link_loss;
    gw += a ? 1 : 0;
    node += b ? 1 : 0;
    both += (a && b) ? 1 : 0;
    m.forget_before(ms(50) * k);
  }
  EXPECT_NEAR(gw / kFrames, 0.5, 0.02);
  EXPECT_NEAR(node / kFrames, 0.5, 0.02);
  EXPECT_NEAR(both / kFrames, 0.25, 0.02);
}

// ---------------------------------------------------------------------------------------------
// Order independence

// One scenario on 6 radios with collisions, capture, losses and Gilbert–Elliott links; the
// frames begin in the same order on every copy of the medium.
struct Scenario {
  std::vector<std::pair<TimeNs, RadioId>> frames;
};

Scenario random_scenario(int count) {
  RandomStream rng(99, StreamPurpose::test, 1);
  Scenario s;
  std::vector<TimeNs> busy(6, -1);
  TimeNs t = 0;
  while (static_cast<int>(s.frames.size()) < count) {
    t += static_cast<TimeNs>(rng.below(4'000'000));  // mean gap 2 ms against 1 ms frames
    const auto sender = static_cast<RadioId>(rng.below(6));
    if (busy[sender] > t) continue;
    busy[sender] = t + ms(1);
    s.frames.emplace_back(t, sender);
  }
  return s;
}

Medium scenario_medium(const Scenario& s, std::vector<TransmissionId>& ids) {
  MediumConfig c = one_ms_frames();
  c.default_link.loss_probability = 0.2;
  Medium m(c, 6, 31337);
  m.set_link(1, kGw, at_power(-50.0));
  LinkModel ge;
  ge.gilbert_elliott = GilbertElliott{0.05, 0.02, 0.05, 0.9};
  m.set_link(2, kGw, ge);
  m.set_link(kGw, 2, ge);
  ge.rx_power_dbm = -45.0;
  m.set_link(3, 4, ge);
  for (const auto& [start, sender] : s.frames) ids.push_back(m.begin(start, sender, 20));
  return m;
}

TEST(OrderIndependence, OutcomesDoNotDependOnTheOrderOrNumberOfQueries) {
  const Scenario s = random_scenario(3000);
  std::vector<TransmissionId> ids_a, ids_b, ids_c;
  Medium a = scenario_medium(s, ids_a);
  Medium b = scenario_medium(s, ids_b);
  Medium c = scenario_medium(s, ids_c);

  std::map<std::pair<TransmissionId, RadioId>, Reception> forward;
  for (const TransmissionId id : ids_a) {
    for (RadioId r = 0; r < 6; ++r) forward[{id, r}] = a.outcome(id, r);
  }
  // Backwards, receivers in reverse, each asked twice.
  for (auto it = ids_b.rbegin(); it != ids_b.rend(); ++it) {
    for (int r = 5; r >= 0; --r) {
      const auto rx = static_cast<RadioId>(r);
      EXPECT_EQ(b.outcome(*it, rx), (forward[{*it, rx}]));
      EXPECT_EQ(b.outcome(*it, rx), (forward[{*it, rx}]));
    }
  }
  // Only a shuffled third of the queries.
  RandomStream rng(5, StreamPurpose::test, 2);
  std::vector<std::pair<TransmissionId, RadioId>> some;
  for (const auto& [key, value] : forward) {
    if (rng.below(3) == 0) some.push_back(key);
  }
  for (std::size_t i = some.size(); i > 1; --i) {
    std::swap(some[i - 1], some[static_cast<std::size_t>(rng.below(i))]);
  }
  for (const auto& key : some) EXPECT_EQ(c.outcome(key.first, key.second), forward[key]);

  // The scenario exercises every rule.
  std::map<Reception, int> kinds;
  for (const auto& [key, value] : forward) ++kinds[value];
  EXPECT_GT(kinds[Reception::received], 1000);
  EXPECT_GT(kinds[Reception::collision], 1000);
  EXPECT_GT(kinds[Reception::half_duplex], 3000);
  EXPECT_GT(kinds[Reception::link_loss], 500);
}

// An isolated frame's record answers as outcome() does at every receiver (GE links and losses
// included), also once the medium has forgotten the frame; a frame near another is not isolated.
TEST(OrderIndependence, AnIsolatedFramesOutcomeIsItsLinksAndOutlivesTheFrame) {
  const Scenario s = random_scenario(3000);
  std::vector<TransmissionId> ids_a, ids_b;
  Medium a = scenario_medium(s, ids_a);
  Medium b = scenario_medium(s, ids_b);
  std::vector<IsolatedFrame> records;
  int near_another = 0;
  for (std::size_t k = 0; k < ids_b.size(); ++k) {
    const std::optional<IsolatedFrame> record = b.isolated(ids_b[k]);
    // Within max airtime + turnaround (1.192 ms) of the neighbour before, or overlapping the next.
    const bool near = (k > 0 && s.frames[k - 1].first + us(1192) > s.frames[k].first) ||
                      (k + 1 < s.frames.size() && s.frames[k + 1].first < s.frames[k].first + ms(1));
    EXPECT_EQ(record.has_value(), !near) << "frame " << k;
    if (!record) {
      ++near_another;
      continue;
    }
    EXPECT_EQ(record->id, ids_b[k]);
    EXPECT_EQ(record->start, s.frames[k].first);
    EXPECT_EQ(record->sender, s.frames[k].second);
    records.push_back(*record);
  }
  b.forget_before(s.frames.back().first + ms(10));
  std::map<Reception, int> kinds;
  for (const IsolatedFrame& record : records) {
    for (RadioId r = 0; r < 6; ++r) {
      const Reception got = b.isolated_outcome(record, r);
      EXPECT_EQ(got, a.outcome(record.id, r)) << "frame " << record.id << " at " << r;
      ++kinds[got];
    }
  }
  EXPECT_GT(records.size(), 500u);
  EXPECT_GT(near_another, 500);
  EXPECT_GT(kinds[Reception::link_loss], 200);
  EXPECT_GT(kinds[Reception::received], 1000);
  EXPECT_EQ(kinds[Reception::collision], 0);
  EXPECT_THROW(b.isolated_outcome(records.front(), 6), std::out_of_range);
  // Lossless: no loss probability and no Gilbert–Elliott states.
  EXPECT_FALSE(a.lossless(3, kGw));  // the default link, 20 % loss
  EXPECT_FALSE(a.lossless(kGw, 2));  // Gilbert–Elliott
  EXPECT_TRUE(a.lossless(1, kGw));   // its own link, without loss
}

// ---------------------------------------------------------------------------------------------
// Memory

// Pure ALOHA on `m` (1000 nodes, 1 ms frames): frame starts a Poisson stream with a mean gap
// of `mean_gap_ns`, each from the next node; the caller asks each frame's GW outcome once it
// has ended and calls forget_before(now) before every frame.
struct AlohaLoad {
  std::size_t most_kept = 0;
  int collisions = 0;
  TimeNs now = 0;  // the last frame's start
};
AlohaLoad drive_pure_aloha(Medium& m, double mean_gap_ns, int frames, std::uint64_t seed) {
  RandomStream rng(seed, StreamPurpose::test, seed);
  std::vector<TransmissionId> pending;
  AlohaLoad load;
  RadioId next = 1;
  for (int k = 0; k < frames; ++k) {
    load.now += static_cast<TimeNs>(-mean_gap_ns * std::log1p(-rng.uniform01()));
    std::erase_if(pending, [&](TransmissionId id) {
      if (m.end_time(id) > load.now) return false;
      load.collisions += m.outcome(id, kGw) == Reception::collision ? 1 : 0;
      return true;
    });
    m.forget_before(load.now);
    pending.push_back(m.begin(load.now, next, 20));
    next = static_cast<RadioId>(next % 1000 + 1);
    load.most_kept = std::max(load.most_kept, m.kept_transmissions());
  }
  return load;
}

// 0.5 frames per ms for a million frames: the medium keeps only the frames near `now`, never
// more than a few dozen.
TEST(Memory, ForgetBeforeKeepsTheTransmissionCountBounded) {
  Medium m(one_ms_frames(), 1001, 3);
  const AlohaLoad load = drive_pure_aloha(m, 2e6, 1'000'000, 3);
  EXPECT_LE(load.most_kept, 30u);
  EXPECT_GE(load.most_kept, 2u);
  // Frames that were dropped can no longer be asked about, nor can frames begin before `now`.
  EXPECT_THROW((void)m.outcome(0, kGw), std::out_of_range);
  m.forget_before(load.now + ms(10));
  EXPECT_THROW(m.begin(load.now + ms(5), 1, 20), std::logic_error);
}

// Forgetting changes no answer that may still be asked. One stream of frames (50 radios, frame
// lengths from 0.8 to 3.4 ms, bursts of heavy load whose frames overlap in long chains and
// quiet spells; capture with unequal powers, link loss) goes to two media; one calls
// forget_before(now) after most frames, sometimes with an earlier time, the other never
// forgets. Every frame's outcome at the GW and at two nodes is asked of both once it has ended:
// the answers agree, and the forgetting medium kept few frames while the other kept them all.
TEST(Memory, ForgettingChangesNoAnswerThatMayStillBeAsked) {
  MediumConfig config;  // airtime from the frame's length
  config.default_link.loss_probability = 0.1;
  constexpr RadioId kRadios = 51;
  const auto make = [&config] {
    Medium m(config, kRadios, 5);
    for (RadioId r = 1; r < kRadios; ++r) m.set_link(r, kGw, at_power(-70.0 + r % 13));
    return m;
  };
  Medium forgetting = make();
  Medium keeping = make();
  RandomStream rng(5, StreamPurpose::test, 5);
  std::vector<TimeNs> radio_free(kRadios, 0);
  std::vector<TransmissionId> on_air;
  TimeNs now = 0;
  std::size_t most_kept = 0;
  std::size_t asked = 0;
  std::map<Reception, int> kinds;
  const auto ask_ended = [&](TimeNs until) {
    std::erase_if(on_air, [&](TransmissionId id) {
      if (forgetting.end_time(id) > until) return false;
      for (const RadioId receiver : {kGw, RadioId{7}, RadioId{23}}) {
        const Reception r = forgetting.outcome(id, receiver);
        EXPECT_EQ(r, keeping.outcome(id, receiver)) << "frame " << id << " at " << receiver;
        ++kinds[r];
        ++asked;
      }
      return true;
    });
  };
  for (int k = 0; k < 20'000; ++k) {
    const double mean_gap_ns = (k / 500) % 2 == 0 ? 2e5 : 3e6;
    now += static_cast<TimeNs>(-mean_gap_ns * std::log1p(-rng.uniform01()));
    ask_ended(now);
    if (rng.below(4) != 0) {
      const TimeNs time = rng.below(8) == 0 ? now - static_cast<TimeNs>(rng.below(2'000'000)) : now;
      forgetting.forget_before(time);
    }
    const auto sender = static_cast<RadioId>(1 + rng.below(kRadios - 1));
    if (radio_free[sender] > now) continue;
    const std::size_t bytes = 20 + rng.below(81);
    const TransmissionId id = forgetting.begin(now, sender, bytes);
    ASSERT_EQ(keeping.begin(now, sender, bytes), id);
    radio_free[sender] = forgetting.end_time(id);
    on_air.push_back(id);
    most_kept = std::max(most_kept, forgetting.kept_transmissions());
  }
  ask_ended(std::numeric_limits<TimeNs>::max());
  EXPECT_GT(asked, 30'000u);
  EXPECT_GT(kinds[Reception::received], 3000);
  EXPECT_GT(kinds[Reception::collision], 3000);
  EXPECT_GT(kinds[Reception::half_duplex], 50);
  EXPECT_GT(kinds[Reception::link_loss], 300);
  EXPECT_LE(most_kept, 200u);
  EXPECT_GT(keeping.kept_transmissions(), 10'000u);
}

// Pure ALOHA far past saturation (G = 5 frames per airtime: every frame overlaps others, and
// the overlaps chain without a gap for the whole run). The caller asks each frame's GW outcome
// when it ends and forgets; the medium keeps only the frames near `now`: those within about an
// airtime and a turnaround (1.2 ms at 5 frames per ms, about 6), a few dozen at most.
TEST(Memory, ForgetBeforeKeepsFewFramesWhenOverlapsNeverStop) {
  Medium m(one_ms_frames(), 1001, 9);
  const AlohaLoad load = drive_pure_aloha(m, 2e5, 200'000, 9);
  EXPECT_GT(load.collisions, 199'000);  // e^{−2G} = 4.5e-5 of the frames get through
  EXPECT_LE(load.most_kept, 40u);
}

//   time (µs)   0         1000   1100   1200       2100   2292
//   node 1      [=== A ===)
//   node 2                       [====== B ======)               B starts 100 µs after A ends
//   forget_before(1200): A ended before 1200, but node 1 is still turning around when B
//   starts, so A is kept while B may be asked about: B's outcome at node 1 stays exact.
//   After B ends (2100) only later frames may be asked about, and they start at 2200 or
//   later: A matters to none of them, B does until 2292 (node 2 turns around until then: a
//   frame starting before 2292 would be missed by node 2).
TEST(Memory, ForgetBeforeKeepsFramesThatStillMatter) {
  Medium m(one_ms_frames(), 3, 3);
  const TransmissionId a = m.begin(us(0), 1, 20);
  const TransmissionId b = m.begin(us(1100), 2, 20);
  m.forget_before(us(1200));
  EXPECT_EQ(m.kept_transmissions(), 2u);
  EXPECT_EQ(m.outcome(b, 1), Reception::half_duplex);
  EXPECT_EQ(m.outcome(a, kGw), Reception::received);
  m.forget_before(us(2100));  // B still on the air: both stay
  EXPECT_EQ(m.kept_transmissions(), 2u);
  m.forget_before(us(2200));  // B ended, node 2 still turning around: B stays, A goes
  EXPECT_EQ(m.kept_transmissions(), 1u);
  EXPECT_THROW((void)m.outcome(a, kGw), std::out_of_range);
  m.forget_before(us(2292));  // nothing can reach back to A or B any more
  EXPECT_EQ(m.kept_transmissions(), 0u);
  EXPECT_THROW((void)m.outcome(b, 1), std::out_of_range);
  EXPECT_THROW(m.begin(us(2291), kGw, 20), std::logic_error);
  const TransmissionId k = m.begin(us(2292), kGw, 20);
  EXPECT_EQ(m.outcome(k, 2), Reception::received);
}

// ---------------------------------------------------------------------------------------------
// Pure ALOHA

// N = 1000 nodes, frame starts a Poisson process of G frames per airtime (1 ms) in total, each
// frame from the next idle node; capture disabled, equal powers, no loss. A frame reaches the GW
// iff no other frame starts within one airtime before or after it: S/G = e^{−2G}
// (Abramson 1970). With 100000 frames per point the binomial standard error is at most 0.0016;
// neighbouring frames' successes are correlated (measured sd over 20 seeds: about 0.002), and
// the tolerance is 0.01.
TEST(PureAloha, DeliveryRatioIsExpMinusTwoG) {
  constexpr int kFrames = 100'000;
  constexpr RadioId kNodes = 1000;
  MediumConfig c = one_ms_frames();
  c.capture_enabled = false;
  for (const double g : {0.25, 0.5, 1.0}) {
    Medium m(c, kNodes + 1, 17);
    RandomStream rng(17, StreamPurpose::test, static_cast<std::uint64_t>(g * 100));
    const double mean_gap_ns = 1e6 / g;
    std::vector<TransmissionId> pending;
    int delivered = 0;
    const auto settle = [&](TimeNs now) {
      std::erase_if(pending, [&](TransmissionId id) {
        if (m.end_time(id) > now) return false;
        delivered += m.outcome(id, kGw) == Reception::received ? 1 : 0;
        return true;
      });
      m.forget_before(now);
    };
    TimeNs now = 0;
    RadioId next = 1;
    for (int k = 0; k < kFrames; ++k) {
      now += static_cast<TimeNs>(std::llround(-mean_gap_ns * std::log1p(-rng.uniform01())));
      settle(now);
      while (m.busy_until(next).value_or(0) > now) next = static_cast<RadioId>(next % kNodes + 1);
      pending.push_back(m.begin(now, next, 20));
      next = static_cast<RadioId>(next % kNodes + 1);
    }
    settle(now + ms(2));
    EXPECT_NEAR(delivered / static_cast<double>(kFrames), std::exp(-2 * g), 0.01) << "G = " << g;
  }
}

}  // namespace
}  // namespace ncsmac::medium
