"""channel_mixer: the virtual air at sample level (docs/radios.md, "Channel mixer"), a C++
block (lib/channel_mixer_impl.cc) made here from numbers or matrices.

Burst PDUs (complex samples, metadata `radio`: the sender, as phy_tx keeps it from the MAC
blocks) come in on one message port `bursts`; the block has one complex output stream per
receiver. Each burst is added to every other receiver's stream, scaled by the link's gain and
a random carrier phase, shifted by the link's delay; overlapping bursts add up sample by
sample, and each receiver's noise is added last, so collisions and capture happen in the
signal that receiver's phy_rx demodulates, not by a rule. A radio hears nothing of the others
while it transmits (half duplex).

A receiver's stream carries only the samples around the bursts that reach it: each burst
with flush_samples of noise before and after, the rest of the air left out. An idle receiver
is handed nothing, so its phy_rx does no work (the receive side of "idle transmitters cost
nothing"). The samples it is handed are those a continuous stream would carry at those
instants (the noise is a function of the absolute sample index and the seed); what is left
out is noise alone, where a receiver finds nothing. The burst's own tail (phy_format.TAIL)
already pushes its last bits through phy_rx's filters, so flush_samples is a margin
(phy_format.flush_samples).

Time is the mixer's sample count (`counts()["samples"]`). A burst starts at the first sample
not yet produced, with realtime at the wall clock's sample if that is later (or at metadata
`start_sample` when that is later, or when the sender's previous burst ends: one burst at a
time per radio), plus the link delay. With realtime the block advances no faster than the
wall clock (as a radio does), in steps of about chunk_s, and its lag (`max_lag_s`) is that of
the samples it hands to receivers;
without it, as fast as the flowgraph takes its samples, and length_samples ends the stream
(for measurements and tests that place their bursts with `start_sample` or `schedule()`).
"""

import numpy as np

from .ncsmac_python import make_channel_mixer


def _matrix(name, value, size):
    """A size × size array from a number (every link) or from rows [sender][receiver]."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        return np.full((size, size), float(array))
    if array.shape != (size, size):
        raise ValueError("%s: shape %s; allowed: a number or %d × %d rows [sender][receiver]"
                         % (name, array.shape, size, size))
    return array


def channel_mixer(radio_count, gain_db=0.0, delay_samples=0, noise_amplitude=0.1, seed=1,
                  sample_rate_hz=200e3, realtime=False, length_samples=0, chunk_s=0.0005,
                  flush_samples=32):
    """The mixer block for radio_count radios; gain_db and delay_samples a number for every
    link or rows [sender][receiver], noise_amplitude a number or one per radio. Its methods:
    schedule(sender, samples, start_sample=0) and counts()."""
    if not isinstance(radio_count, int) or not 2 <= radio_count <= 1024:
        raise ValueError("radio_count: %r; allowed: an integer 2..1024" % (radio_count,))
    gain = _matrix("gain_db", gain_db, radio_count)
    delay = _matrix("delay_samples", delay_samples, radio_count)
    if np.any(delay < 0) or np.any(delay != np.round(delay)):
        raise ValueError("delay_samples: allowed: whole numbers >= 0")
    noise = np.broadcast_to(np.asarray(noise_amplitude, dtype=float), (radio_count,))
    if np.any(noise < 0) or not np.all(np.isfinite(noise)):
        raise ValueError("noise_amplitude: allowed: a number >= 0 or one per radio")
    if not sample_rate_hz > 0:
        raise ValueError("sample_rate_hz: %r; allowed: > 0" % (sample_rate_hz,))
    if not isinstance(flush_samples, int) or flush_samples < 0:
        raise ValueError("flush_samples: %r; allowed: an integer >= 0" % (flush_samples,))
    return make_channel_mixer(radio_count, gain.ravel().tolist(),
                              delay.astype(np.int64).ravel().tolist(), noise.tolist(), int(seed),
                              float(sample_rate_hz), bool(realtime), int(length_samples),
                              float(chunk_s), flush_samples)
