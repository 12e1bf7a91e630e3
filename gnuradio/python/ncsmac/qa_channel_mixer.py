#!/usr/bin/env python3
"""channel_mixer with phy_tx/phy_rx: collisions and capture happen in the signal. Two data
frames from two nodes reach the gateway (radio 0): apart, both are decoded; overlapping at
equal power, both are lost; one 10 dB stronger that starts first is captured. Malformed
messages are counted, a transmitting radio hears nothing, bad parameters name themselves.

Offline (air_trial: bursts placed at chosen samples, fixed seeds), so each case is the same
signal at every run. Each case repeats 8 times with fresh carrier phases and noise; the
outcome asserted held in 40 of 40 trials when measured (tools/radio/capture_sweep.py gives
the whole table, docs/calibration.md), so a PHY or mixer change that moves it fails here.
"""

import os
import sys
import time
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import pmt  # noqa: E402
from gnuradio import blocks, gr  # noqa: E402
from gnuradio import ncsmac  # noqa: E402

import qa_support as qa  # noqa: E402

TRIALS = 8
GATEWAY, NODE_A, NODE_B = 0, 1, 2


def frames_of(loop):
    return [qa.data_frame(loop, k, k, [float(k), 2.0, 3.0, 4.0]) for k in range(TRIALS)]


A_FRAMES, B_FRAMES = frames_of(NODE_A), frames_of(NODE_B)
BURSTS = ncsmac.air_trial.modulate(A_FRAMES + B_FRAMES)
A_BURSTS, B_BURSTS = BURSTS[:TRIALS], BURSTS[TRIALS:]
BURST = len(BURSTS[0])


def gateway_hears(b_offset, b_gain_db, a_gain_db=0.0):
    """A at the start of each trial, B b_offset samples later; what radio 0 decodes."""
    gains = np.full((3, 3), -200.0)
    gains[NODE_A, GATEWAY] = a_gain_db
    gains[NODE_B, GATEWAY] = b_gain_db
    spacing = 3 * BURST + 2000
    placements = []
    for k in range(TRIALS):
        placements.append((NODE_A, A_BURSTS[k], 1000 + k * spacing))
        placements.append((NODE_B, B_BURSTS[k], 1000 + k * spacing + b_offset))
    result = ncsmac.air_trial.receive(3, placements, 1000 + TRIALS * spacing, [GATEWAY],
                                      gain_db=gains, noise_amplitude=0.05, seed=4)
    frames, _ = result[GATEWAY]
    return sum(f in frames for f in A_FRAMES), sum(f in frames for f in B_FRAMES)


class ChannelMixerTest(unittest.TestCase):
    def test_bursts_apart_are_both_delivered(self):
        self.assertEqual(gateway_hears(BURST + 200, 0.0), (TRIALS, TRIALS))

    def test_equal_power_overlap_loses_both(self):
        for offset in (0, BURST // 4, BURST // 2):
            self.assertEqual(gateway_hears(offset, 0.0), (0, 0), offset)

    def test_ten_db_stronger_frame_that_starts_first_is_captured(self):
        # Overlaps of 1, 1/2 and 1/4 of a burst; with the weaker frame's start within the
        # stronger one's header (overlap 0.75..0.95) capture at 10 dB is less sure (72..95 %
        # measured, docs/calibration.md), so those are the sweep's to show, not a test's.
        for offset in (0, BURST // 2, 3 * BURST // 4):
            self.assertEqual(gateway_hears(offset, -10.0), (TRIALS, 0), offset)

    def test_a_transmitting_radio_hears_nothing(self):
        # Node 1 sends while node 2's burst is on the air: node 1 decodes nothing of it
        # (half duplex), the gateway decodes neither (they overlap), node 2 decodes nothing
        # of node 1 either; alone, node 2's burst reaches node 1.
        frames = [qa.poll_frame(1), qa.poll_frame(2), qa.poll_frame(3)]
        bursts = ncsmac.air_trial.modulate(frames)
        placements = [(2, bursts[1], 500), (1, bursts[0], 600), (2, bursts[2], 8000)]
        result = ncsmac.air_trial.receive(3, placements, 12000, [0, 1, 2])
        self.assertEqual(result[1][0], [frames[2]])
        self.assertEqual(result[2][0], [])
        self.assertEqual(result[0][0], [frames[2]])

    def test_a_radio_sends_one_burst_at_a_time(self):
        # Two frames of one node asked for at once: the second follows the first, both arrive.
        frames = [qa.poll_frame(1), qa.poll_frame(2)]
        bursts = ncsmac.air_trial.modulate(frames)
        placements = [(1, bursts[0], 500), (1, bursts[1], 500)]
        result = ncsmac.air_trial.receive(2, placements, 500 + 2 * len(bursts[0]) + 3000, [0])
        self.assertEqual(result[0][0], frames)

    def test_an_idle_receiver_is_handed_nothing(self):
        # One burst of node 1 that the gateway hears and node 2 does not (no link): the
        # gateway is handed the burst with flush samples either side, the sender and node 2
        # nothing, while 50000 samples of air pass. Without noise, what the gateway gets is
        # the burst turned by one carrier phase between zeros.
        burst = BURSTS[0]
        flush = 40
        gains = np.zeros((3, 3))
        gains[1, 2] = -np.inf
        tb = gr.top_block()
        mixer = ncsmac.channel_mixer(3, gain_db=gains, noise_amplitude=0.0, length_samples=50000,
                                     flush_samples=flush)
        sinks = [blocks.vector_sink_c() for _ in range(3)]
        for k, sink in enumerate(sinks):
            tb.connect((mixer, k), sink)
        mixer.schedule(1, burst, 10000)
        tb.run()
        self.assertEqual(mixer.counts()["samples"], 50000)
        self.assertEqual(mixer.counts()["delivered"], [len(burst) + 2 * flush, 0, 0])
        heard = np.array(sinks[0].data(), dtype=np.complex64)
        self.assertEqual([len(s.data()) for s in sinks], [len(burst) + 2 * flush, 0, 0])
        np.testing.assert_array_equal(heard[:flush], 0)
        np.testing.assert_array_equal(heard[-flush:], 0)
        turn = heard[flush] / burst[0]
        self.assertAlmostEqual(abs(turn), 1.0, places=5)
        np.testing.assert_allclose(heard[flush:-flush], turn * burst, atol=1e-5)

    def test_a_receiver_is_handed_what_a_continuous_stream_carries(self):
        # The same air with flush 0 and with flush 8000 (more than every gap and the first
        # burst's start: the whole stream): the samples of each burst are the same, noise
        # included (a function of the sample index and the seed, not of what was handed).
        def heard(flush):
            tb = gr.top_block()
            mixer = ncsmac.channel_mixer(2, noise_amplitude=0.1, seed=9, length_samples=30000,
                                         flush_samples=flush)
            sink = blocks.vector_sink_c()
            tb.connect((mixer, 0), sink)
            tb.connect((mixer, 1), blocks.null_sink(gr.sizeof_gr_complex))
            for start in (5000, 5000 + BURST + 2500, 20000):
                mixer.schedule(1, BURSTS[0], start)
            tb.run()
            return np.array(sink.data(), dtype=np.complex64)
        gated, continuous = heard(0), heard(8000)
        self.assertEqual(len(gated), 3 * BURST)
        self.assertEqual(len(continuous), 30000)
        for k, start in enumerate((5000, 5000 + BURST + 2500, 20000)):
            np.testing.assert_array_equal(
                gated[k * BURST:(k + 1) * BURST],
                continuous[start:start + BURST])

    def test_a_frame_leaves_the_receiver_with_nothing_after_it(self):
        # A receiver is handed nothing after a burst's flush samples: the frame must come out
        # of phy_rx then, not when the next burst pushes it through (at both rates the
        # module uses). The mixer runs free; each frame is waited for before the next is sent.
        for rate_hz, sps in ((200e3, 4), (500e3, 2)):
            frames = [qa.data_frame(1, k, k, [0.5]) for k in range(3)]
            bursts = ncsmac.air_trial.modulate(frames, rate_hz, sps)
            tb = gr.top_block()
            mixer = ncsmac.channel_mixer(2, noise_amplitude=0.05, sample_rate_hz=rate_hz,
                                         flush_samples=ncsmac.phy_format.flush_samples(sps))
            rx = ncsmac.phy_rx(rate_hz, sps)
            sink = blocks.message_debug()
            tb.connect((mixer, 0), rx)
            tb.connect((mixer, 1), blocks.null_sink(gr.sizeof_gr_complex))
            tb.msg_connect(rx, "pdus", sink, "store")
            tb.start()
            alone = []  # per burst: decoded before anything followed it
            for k, burst in enumerate(bursts):
                mixer.schedule(1, burst)
                alone.append(qa.wait_until(lambda: sink.num_messages() > k, 2.0))
            tb.stop()
            tb.wait()
            self.assertEqual(alone, [True] * 3, sps)
            self.assertEqual([qa.pdu_data(sink.get_message(k)) for k in range(3)], frames)

    def test_in_real_time_a_burst_after_an_idle_stretch_starts_on_the_wall_clock(self):
        # 0.3 s of idle air, then one burst: the scheduler does not call the mixer while it
        # hands nothing, so the burst is placed at the wall clock's sample and the count jumps
        # over the idle stretch. Placed at the count where the air fell idle, the burst would
        # be handed 0.3 s late by the wall clock (the lag) and close the gap before it. The
        # bounds: the count has passed 0.3 s of samples once the burst is handed, and the lag
        # of the handed samples stays under 50 ms (a work call a loaded host delays by tens
        # of ms; a burst handed at the stale count lags by the whole 0.3 s).
        rate = 200e3
        tb = gr.top_block()
        mixer = ncsmac.channel_mixer(2, noise_amplitude=0.0, sample_rate_hz=rate, realtime=True)
        for k in range(2):
            tb.connect((mixer, k), blocks.null_sink(gr.sizeof_gr_complex))
        tb.start()
        time.sleep(0.3)
        # Through the message port, as phy_tx sends (a message wakes the block's thread;
        # schedule() called from here would wait for the scheduler's next periodic wakeup).
        radio = pmt.dict_add(pmt.make_dict(), pmt.intern("radio"), pmt.from_long(1))
        mixer.to_basic_block()._post(
            pmt.intern("bursts"), pmt.cons(radio, pmt.init_c32vector(BURST, list(BURSTS[0]))))
        handed = qa.wait_until(lambda: mixer.counts()["delivered"][0] >= BURST, 2.0)
        tb.stop()
        tb.wait()
        counts = mixer.counts()
        self.assertTrue(handed, counts)
        self.assertGreaterEqual(counts["samples"], 0.3 * rate)
        self.assertLess(counts["max_lag_s"], 0.05)

    def test_malformed_messages_are_counted(self):
        tb = gr.top_block()
        mixer = ncsmac.channel_mixer(3, length_samples=20000)
        for k in range(3):
            tb.connect((mixer, k), blocks.null_sink(gr.sizeof_gr_complex))
        port = pmt.intern("bursts")
        radio = pmt.dict_add(pmt.make_dict(), pmt.intern("radio"), pmt.from_long(1))
        wrong_radio = pmt.dict_add(pmt.make_dict(), pmt.intern("radio"), pmt.from_long(7))
        bad = [pmt.intern("nonsense"), pmt.cons(pmt.make_dict(), pmt.init_c32vector(1, [1j])),
               pmt.cons(radio, pmt.init_u8vector(2, [1, 2])),
               pmt.cons(wrong_radio, pmt.init_c32vector(1, [1j])),
               pmt.cons(radio, pmt.init_c32vector(0, [])),
               pmt.cons(pmt.dict_add(radio, pmt.intern("start_sample"), pmt.intern("soon")),
                        pmt.init_c32vector(1, [1j]))]
        for message in bad:
            mixer.to_basic_block()._post(port, message)
        mixer.to_basic_block()._post(port, pmt.cons(radio, pmt.init_c32vector(2, [1, 1j])))
        tb.start()
        qa.wait_until(lambda: mixer.counts()["malformed"] + mixer.counts()["bursts"] == 7, 5)
        tb.stop()
        tb.wait()
        self.assertEqual(mixer.counts()["malformed"], 6)
        self.assertEqual(mixer.counts()["bursts"], 1)

    def test_bad_parameters_name_themselves(self):
        with self.assertRaisesRegex(ValueError, "radio_count: 1; allowed"):
            ncsmac.channel_mixer(1)
        with self.assertRaisesRegex(ValueError, r"gain_db: shape \(2, 2\); allowed"):
            ncsmac.channel_mixer(3, gain_db=[[0, 0], [0, 0]])
        with self.assertRaisesRegex(ValueError, "delay_samples: allowed"):
            ncsmac.channel_mixer(3, delay_samples=-1)
        with self.assertRaisesRegex(ValueError, "noise_amplitude: allowed"):
            ncsmac.channel_mixer(3, noise_amplitude=[0.1, -1, 0])
        with self.assertRaisesRegex(ValueError, "flush_samples: -1; allowed"):
            ncsmac.channel_mixer(3, flush_samples=-1)
        with self.assertRaisesRegex(ValueError, r"schedule: sender 3; allowed: 0..2"):
            ncsmac.channel_mixer(3).schedule(3, BURSTS[0])


if __name__ == "__main__":
    unittest.main()
