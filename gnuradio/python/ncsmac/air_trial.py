"""Offline runs of the radio stack for tests and measurements (no real time): frames to
bursts through phy_tx, bursts placed at chosen samples through channel_mixer, each
receiver's stream through its own phy_rx. The signal depends only on the frames, the
placements, the gains and the seed, never on the scheduler.
"""

import time

import numpy as np
import pmt
from gnuradio import blocks, gr

from . import phy_format
from .channel_mixer import channel_mixer
from .phy_rx import phy_rx
from .phy_tx import phy_tx


def settle(count, quiet_s=0.2):
    """Waits until count() has not changed for quiet_s (messages still in flight after a
    stream ended)."""
    last = count()
    while True:
        time.sleep(quiet_s)
        now = count()
        if now == last:
            return
        last = now


def modulate(frames, sample_rate_hz=200e3, samples_per_symbol=4):
    """The burst (complex numpy array) of each frame (bytes), in order."""
    tb = gr.top_block()
    tx = phy_tx(sample_rate_hz, samples_per_symbol)
    sink = blocks.message_debug()
    tb.msg_connect(tx, "bursts", sink, "store")
    tb.start()
    for frame in frames:
        tx.post(frame)
    deadline = time.monotonic() + 10 + 0.01 * len(frames)
    while sink.num_messages() < len(frames) and time.monotonic() < deadline:
        time.sleep(0.005)
    tb.stop()
    tb.wait()
    if sink.num_messages() != len(frames):
        raise RuntimeError("phy_tx made %d of %d bursts" % (sink.num_messages(), len(frames)))
    return [np.array(pmt.c32vector_elements(pmt.cdr(sink.get_message(k))), dtype=np.complex64)
            for k in range(len(frames))]


def receive(radio_count, placements, length_samples, receivers, gain_db=0.0,
            noise_amplitude=0.1, seed=1, sample_rate_hz=200e3, samples_per_symbol=4):
    """Runs the mixer with `placements` [(sender, samples, start_sample)] for length_samples
    and returns, per radio in `receivers`, the frames its phy_rx decoded (bytes, in order)
    and the count of CRC failures: {radio: (frames, crc_failed)}."""
    tb = gr.top_block()
    mixer = channel_mixer(radio_count, gain_db=gain_db, noise_amplitude=noise_amplitude,
                          seed=seed, sample_rate_hz=sample_rate_hz,
                          length_samples=length_samples,
                          flush_samples=phy_format.flush_samples(samples_per_symbol))
    for sender, samples, start in placements:
        mixer.schedule(sender, samples, start)
    chains = {}
    for radio in range(radio_count):
        if radio in receivers:
            rx = phy_rx(sample_rate_hz, samples_per_symbol)
            sink = blocks.message_debug()
            tb.connect((mixer, radio), rx)
            tb.msg_connect(rx, "pdus", sink, "store")
            chains[radio] = (rx, sink)
        else:
            tb.connect((mixer, radio), blocks.null_sink(gr.sizeof_gr_complex))
    tb.run()
    settle(lambda: sum(s.num_messages() + r.crc_failed() for r, s in chains.values()))
    return {radio: ([bytes(pmt.u8vector_elements(pmt.cdr(sink.get_message(k))))
                     for k in range(sink.num_messages())], rx.crc_failed())
            for radio, (rx, sink) in chains.items()}
