#!/usr/bin/env python3
"""phy_tx and phy_rx back to back: every frame type of the wire format, as bursts separated by
silence and buried in noise, comes out of the receiver byte for byte with its CRC; noise
alone decodes nothing and is counted, never raised; malformed messages to the transmitter are
counted and dropped; the airtime is the one phy_format states.

Bursts are made by phy_tx in one flowgraph, then laid into a sample array (numpy, fixed
seed) that a vector source plays into phy_rx in another, so the signal is the same at every
run; only the scheduler's timing varies, which the receiver's output does not depend on.
"""

import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import pmt  # noqa: E402
from gnuradio import blocks, gr, pdu  # noqa: E402
from gnuradio import ncsmac  # noqa: E402

import qa_support as qa  # noqa: E402

SAMPLE_RATE_HZ = 200e3
SPS = 4


def make_bursts(frames, sps=SPS):
    tb = gr.top_block()
    tx = ncsmac.phy_tx(SAMPLE_RATE_HZ, sps)
    sink = blocks.message_debug()
    tb.msg_connect(tx, "bursts", sink, "store")
    tb.start()
    for k, frame in enumerate(frames):
        meta = pmt.dict_add(pmt.make_dict(), pmt.intern("radio"), pmt.from_long(k))
        tx.post(frame, meta)
    qa.wait_until(lambda: sink.num_messages() == len(frames), 10)
    tb.stop()
    tb.wait()
    messages = [sink.get_message(k) for k in range(sink.num_messages())]
    return [(pmt.to_python(pmt.car(m)), np.array(pmt.c32vector_elements(pmt.cdr(m))))
            for m in messages]


def receive(samples, sps=SPS):
    tb = gr.top_block()
    source = blocks.vector_source_c(samples.astype(np.complex64).tolist())
    rx = ncsmac.phy_rx(SAMPLE_RATE_HZ, sps)
    sink = blocks.message_debug()
    tb.connect(source, rx)
    tb.msg_connect(rx, "pdus", sink, "store")
    tb.run()
    # The last PDUs may still be in the message queues when the stream ends.
    ncsmac.air_trial.settle(lambda: sink.num_messages() + rx.crc_failed())
    return [qa.pdu_data(sink.get_message(k)) for k in range(sink.num_messages())], rx


def noise(rng, count, amplitude):
    return amplitude * (rng.standard_normal(count) + 1j * rng.standard_normal(count)) / np.sqrt(2)


class PhyTest(unittest.TestCase):
    def test_every_frame_type_survives_noise(self):
        frames = qa.every_frame_type()
        bursts = make_bursts(list(frames.values()))
        self.assertEqual(len(bursts), len(frames))
        for (meta, samples), (name, frame) in zip(bursts, frames.items()):
            # The sender's metadata rides along (the channel mixer reads it).
            self.assertIn("radio", meta, name)
            self.assertEqual(len(samples),
                             ncsmac.phy_format.burst_samples(len(frame), SPS), name)
            self.assertTrue(np.allclose(np.abs(samples), 1.0, atol=1e-4), name)  # GMSK: constant envelope
        rng = np.random.default_rng(15)
        gap = 400
        signal = np.concatenate(
            [np.concatenate([np.zeros(gap + int(rng.integers(0, 97))), s]) for _, s in bursts] * 3
            + [np.zeros(2000)])
        # Noise amplitude 0.2 against unit-amplitude bursts: SNR 14 dB in the 200 kHz band,
        # about 17 dB in the receiver's 75 kHz channel filter; the prototype decoded every
        # frame up to amplitude 0.3 and lost about half at 0.5, so 0.2 has a wide margin.
        received, rx = receive(signal + noise(rng, len(signal), 0.2))
        expected = list(frames.values()) * 3
        self.assertEqual(received, expected)
        self.assertEqual(rx.crc_failed(), 0)

    def test_stream_output_tags_each_burst_for_a_usrp_sink(self):
        frames = [qa.poll_frame(1), qa.ack_frame(2, 5, 6)]
        tb = gr.top_block()
        tx = ncsmac.phy_tx(SAMPLE_RATE_HZ, SPS, stream_output=True)
        sink = blocks.vector_sink_c()
        tb.connect(tx, sink)
        tb.start()
        # A frame that arrives while the previous burst is still queued joins it (one USRP
        # burst, pdu_to_stream's EARLY_BURST_APPEND), so the second waits for the first.
        first = ncsmac.phy_format.burst_samples(len(frames[0]), SPS)
        total = sum(ncsmac.phy_format.burst_samples(len(f), SPS) for f in frames)
        tx.post(frames[0])
        self.assertTrue(qa.wait_until(lambda: len(sink.data()) >= first, 10))
        tx.post(frames[1])
        self.assertTrue(qa.wait_until(lambda: len(sink.data()) >= total, 10))
        tb.stop()
        tb.wait()
        self.assertEqual(len(sink.data()), total)
        tags = sorted((t.offset, pmt.symbol_to_string(t.key)) for t in sink.tags()
                      if pmt.symbol_to_string(t.key) in ("tx_sob", "tx_eob"))
        self.assertEqual(tags, [(0, "tx_sob"), (first - 1, "tx_eob"),
                                (first, "tx_sob"), (total - 1, "tx_eob")])

    def test_malformed_messages_to_tx_are_counted_and_it_goes_on(self):
        tb = gr.top_block()
        tx = ncsmac.phy_tx(SAMPLE_RATE_HZ, SPS)
        sink = blocks.message_debug()
        tb.msg_connect(tx, "bursts", sink, "store")
        tb.start()
        port = pmt.intern("in")
        for message in [pmt.intern("nonsense"), pmt.cons(pmt.make_dict(), pmt.init_u8vector(0, [])),
                        pmt.cons(pmt.make_dict(), pmt.init_f32vector(2, [1, 2])),
                        pmt.cons(pmt.intern("meta"), pmt.init_u8vector(1, [1])),
                        pmt.cons(pmt.make_dict(), pmt.init_u8vector(4096, [0] * 4096))]:
            tx.guard.to_basic_block()._post(port, message)
        tx.post(qa.poll_frame(1))
        ok = qa.wait_until(lambda: sink.num_messages() == 1, 10)
        tb.stop()
        tb.wait()
        self.assertTrue(ok)
        self.assertEqual(tx.rejected(), 5)

    def test_other_samples_per_symbol(self):
        frames = [qa.poll_frame(1), qa.data_frame(1, 0, 0, [1.0])]
        bursts = make_bursts(frames, sps=8)
        signal = np.concatenate([np.concatenate([np.zeros(800), s]) for _, s in bursts]
                                + [np.zeros(4000)])
        received, _ = receive(signal + noise(np.random.default_rng(3), len(signal), 0.2), sps=8)
        self.assertEqual(received, frames)

    def test_noise_alone_decodes_nothing(self):
        rng = np.random.default_rng(7)
        count = int(SAMPLE_RATE_HZ)  # one second of air
        for amplitude in (0.01, 1.0, 100.0):
            received, rx = receive(noise(rng, count, amplitude))
            self.assertEqual(received, [], amplitude)
            # A header found by chance yields a frame whose CRC fails (counted); a pass
            # needs 64 access-code bits within 4 errors, equal lengths and a 16-bit CRC.
            self.assertEqual(rx.frames_passed(), 0)
            self.assertGreaterEqual(rx.headers_found(), rx.crc_failed())

    def test_airtime(self):
        # 18 bytes of framing (preamble 4, access code 8, length twice 4, tail 2)
        # per frame, 8 bits each, 4 samples a bit at 200 kS/s: 20 µs a bit, 160 µs a byte.
        self.assertEqual(ncsmac.phy_format.OVERHEAD_BYTES, 18)
        self.assertAlmostEqual(ncsmac.phy_format.airtime_s(14, 200e3, 4), 32 * 8 * 4 / 200e3)
        self.assertAlmostEqual(ncsmac.phy_format.airtime_s(59, 200e3, 4), 77 * 160e-6)

    def test_pdu_counter_counts_each_port(self):
        # phy_rx's counts come from it: 3 messages on one port, 1 on another, none on a third.
        counter = ncsmac.pdu_counter(["found", "passed", "failed"])
        tb = gr.top_block()
        silent = pdu.pdu_filter(pmt.intern("never"), pmt.PMT_T)  # gets nothing, sends nothing
        tb.msg_connect(silent, "pdus", counter, "failed")
        tb.start()
        for port, messages in (("found", 3), ("passed", 1)):
            for _ in range(messages):
                counter.to_basic_block()._post(pmt.intern(port), pmt.intern("anything"))
        qa.wait_until(lambda: counter.count("found") + counter.count("passed") == 4, 5)
        tb.stop()
        tb.wait()
        self.assertEqual([counter.count(p) for p in ("found", "passed", "failed")], [3, 1, 0])
        with self.assertRaisesRegex(ValueError, "count: no port 'other'"):
            counter.count("other")
        with self.assertRaisesRegex(ValueError, "ports: 'a'; allowed: distinct names"):
            ncsmac.pdu_counter(["a", "a"])
        with self.assertRaisesRegex(ValueError, "ports: none; allowed"):
            ncsmac.pdu_counter([])

    def test_bad_parameters_name_themselves(self):
        with self.assertRaisesRegex(ValueError, "samples_per_symbol: 1; allowed"):
            ncsmac.phy_tx(200e3, 1)
        with self.assertRaisesRegex(ValueError, "sample_rate_hz: 0; allowed"):
            ncsmac.phy_rx(0, 4)
        with self.assertRaisesRegex(ValueError, "bt: 2; allowed"):
            ncsmac.phy_tx(200e3, 4, 2)


if __name__ == "__main__":
    unittest.main()
