"""channel_mixer: the virtual air at sample level (docs/radios.md, "Channel mixer").

Burst PDUs (complex samples, metadata `radio`: the sender, as phy_tx keeps it from the MAC
blocks) come in on one message port `bursts`; the block has one complex output stream per
receiver. Each burst is added to every other receiver's stream, scaled by the link's gain and
a random carrier phase, shifted by the link's delay; overlapping bursts add up sample by
sample, and each receiver's noise is added last, so collisions and capture happen in the
signal that receiver's phy_rx demodulates, not by a rule. A radio hears nothing of the others
while it transmits (half duplex: its stream carries only noise then). Transmitters are not
streams: an idle one costs nothing, and a burst costs its own length once per receiver.

Time is the output's sample count. A burst starts at the first sample not yet produced (or
at metadata `start_sample` when that is later, or when the sender's previous burst ends: one
burst at a time per radio), plus the link delay. With realtime the block
produces samples no faster than the wall clock (as a radio does), in chunks of about
chunk_s; without it, as fast as the flowgraph takes them, and length_samples ends the stream
(for measurements and tests that place their bursts with `start_sample` or schedule()).

Python with numpy rather than C++: a work call costs, per receiver, one copy of noise from a
table and one add per burst on the air, all vectorised, and the Python overhead per call is
paid once per chunk, not per sample. Measured (load average 19, shared machine): 16 radios
at 1 MS/s take 0.27 CPU s per second of air, while each receiver's phy_rx (C++ blocks) takes
0.08–0.12: the mixer is not what limits the node count, so a C++ port would buy little.
"""

import threading
import time

import numpy as np
import pmt
from gnuradio import gr


NOISE_TABLE = 1 << 20  # complex samples: 8 MiB, 1 s at 1 MS/s
NOISE_BLOCK = 4096


def _mix64(x):
    """SplitMix64's finaliser: a 64-bit hash."""
    x = (x + 0x9E3779B97F4A7C15) & 0xFFFFFFFFFFFFFFFF
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & 0xFFFFFFFFFFFFFFFF
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & 0xFFFFFFFFFFFFFFFF
    return x ^ (x >> 31)


def _matrix(name, value, size, default):
    """A size × size list of floats from a number (every link) or from rows [sender][receiver]."""
    if value is None:
        value = default
    if np.isscalar(value):
        return np.full((size, size), float(value))
    array = np.asarray(value, dtype=float)
    if array.shape != (size, size):
        raise ValueError("%s: shape %s; allowed: a number or %d × %d rows [sender][receiver]"
                         % (name, array.shape, size, size))
    return array


class channel_mixer(gr.sync_block):
    def __init__(self, radio_count, gain_db=0.0, delay_samples=0, noise_amplitude=0.1,
                 seed=1, sample_rate_hz=200e3, realtime=False, length_samples=0,
                 chunk_s=0.0005):
        if not isinstance(radio_count, int) or not 2 <= radio_count <= 1024:
            raise ValueError("radio_count: %r; allowed: an integer 2..1024" % (radio_count,))
        gain = _matrix("gain_db", gain_db, radio_count, 0.0)
        delay = _matrix("delay_samples", delay_samples, radio_count, 0)
        if np.any(delay < 0) or np.any(delay != np.round(delay)):
            raise ValueError("delay_samples: allowed: whole numbers >= 0")
        noise = np.broadcast_to(np.asarray(noise_amplitude, dtype=float), (radio_count,))
        if np.any(noise < 0) or not np.all(np.isfinite(noise)):
            raise ValueError("noise_amplitude: allowed: a number >= 0 or one per radio")
        if not sample_rate_hz > 0:
            raise ValueError("sample_rate_hz: %r; allowed: > 0" % (sample_rate_hz,))
        gr.sync_block.__init__(self, "ncsmac_channel_mixer", in_sig=None,
                               out_sig=[np.complex64] * radio_count)
        self.radio_count = radio_count
        self.amplitude = np.where(np.isfinite(gain), 10.0 ** (gain / 20.0), 0.0)
        np.fill_diagonal(self.amplitude, 0.0)
        self.delay = delay.astype(np.int64)
        # The noise's standard deviation per complex sample (half in I, half in Q).
        self.noise_std = noise / np.sqrt(2.0)
        # Noise: one table of Gaussian samples, read by each receiver in blocks of
        # NOISE_BLOCK samples from an offset that is a hash of (seed, receiver, block index),
        # so a receiver's noise is a function of the absolute sample index alone (whatever
        # sizes the scheduler's work calls have) and costs a copy, not a draw, per sample.
        seeds = np.random.SeedSequence(seed)
        table_rng, phase_rng = [np.random.default_rng(s) for s in seeds.spawn(2)]
        self.noise_table = table_rng.standard_normal(2 * NOISE_TABLE, dtype=np.float32).view(
            np.complex64)
        self.noise_key = int(seeds.generate_state(1, np.uint64)[0])
        self.phase_rng = phase_rng
        self.sample_rate_hz = float(sample_rate_hz)
        self.realtime = realtime
        self.length_samples = int(length_samples)
        self.chunk = max(1, int(chunk_s * sample_rate_hz))
        self.lock = threading.Lock()
        self.produced = 0
        self.pending = [[] for _ in range(radio_count)]  # per receiver: (start, samples)
        self.deaf = [[] for _ in range(radio_count)]     # per radio: (start, end) transmitting
        self.busy_until = [0] * radio_count
        self.bursts = 0
        self.malformed = 0
        self.started_s = None
        self.lag_s = 0.0
        self.max_lag_s = 0.0
        self.message_port_register_in(pmt.intern("bursts"))
        self.set_msg_handler(pmt.intern("bursts"), self._handle_burst)

    def _handle_burst(self, message):
        try:
            meta, data = pmt.car(message), pmt.cdr(message)
            sender = pmt.to_python(pmt.dict_ref(meta, pmt.intern("radio"), pmt.PMT_NIL))
            start = int(pmt.to_python(
                pmt.dict_ref(meta, pmt.intern("start_sample"), pmt.from_long(0))))
            samples = np.asarray(pmt.c32vector_elements(data), dtype=np.complex64)
        except Exception:  # noqa: BLE001 (not a complex PDU with a radio and a whole start)
            self.malformed += 1
            return
        if not isinstance(sender, int) or not 0 <= sender < self.radio_count or not len(samples):
            self.malformed += 1
            return
        self.schedule(sender, samples, start)

    def schedule(self, sender, samples, start_sample=0):
        """Puts one burst of `sender` on the air from max(start_sample, the next sample)."""
        samples = np.asarray(samples, dtype=np.complex64)
        with self.lock:
            # A radio sends one burst at a time: a burst that comes while the sender's previous
            # one is still on the air follows it (as a radio's transmit queue would).
            start = max(int(start_sample), self.produced, self.busy_until[sender])
            self.busy_until[sender] = start + len(samples)
            self.bursts += 1
            self.deaf[sender].append((start, start + len(samples)))
            phases = np.exp(2j * np.pi * self.phase_rng.random(self.radio_count))
            for receiver in range(self.radio_count):
                amplitude = self.amplitude[sender, receiver]
                if amplitude > 0:
                    self.pending[receiver].append(
                        (start + int(self.delay[sender, receiver]),
                         (samples * np.complex64(amplitude * phases[receiver]))))

    def _samples_allowed(self, wanted):
        if not self.realtime:
            return wanted
        now = time.monotonic()
        if self.started_s is None:
            self.started_s = now
        due = int((now - self.started_s) * self.sample_rate_hz) - self.produced
        if due < self.chunk:
            time.sleep((self.chunk - due) / self.sample_rate_hz)
            due = self.chunk
        return min(wanted, due)

    def work(self, input_items, output_items):
        n = len(output_items[0])
        if self.length_samples:
            n = min(n, self.length_samples - self.produced)
            if n <= 0:
                return -1  # WORK_DONE
        n = self._samples_allowed(n)
        with self.lock:
            first, end = self.produced, self.produced + n
            for receiver, out in enumerate(output_items):
                out[:n] = 0
                keep = []
                for start, samples in self.pending[receiver]:
                    lo, hi = max(start, first), min(start + len(samples), end)
                    if lo < hi:
                        out[lo - first:hi - first] += samples[lo - start:hi - start]
                    if start + len(samples) > end:
                        keep.append((start, samples))
                self.pending[receiver] = keep
                deaf = []
                for start, stop in self.deaf[receiver]:
                    lo, hi = max(start, first), min(stop, end)
                    if lo < hi:
                        out[lo - first:hi - first] = 0
                    if stop > end:
                        deaf.append((start, stop))
                self.deaf[receiver] = deaf
                if self.noise_std[receiver] > 0:
                    self._add_noise(receiver, out, first, end)
            self.produced = end
            if self.realtime:
                self.lag_s = time.monotonic() - self.started_s - end / self.sample_rate_hz
                self.max_lag_s = max(self.max_lag_s, self.lag_s)
        return n

    def _add_noise(self, receiver, out, first, end):
        std = np.float32(self.noise_std[receiver])
        position = first
        while position < end:
            block = position // NOISE_BLOCK
            stop = min(end, (block + 1) * NOISE_BLOCK)
            offset = _mix64(self.noise_key ^ (receiver << 40) ^ block) % (NOISE_TABLE - NOISE_BLOCK)
            offset += position - block * NOISE_BLOCK
            out[position - first:stop - first] += self.noise_table[offset:offset + stop - position] * std
            position = stop

    def counts(self):
        """Bursts taken, malformed messages dropped, samples produced per receiver and, in
        real time, how far the output lags the wall clock (s) now and at most."""
        with self.lock:
            return {"bursts": self.bursts, "malformed": self.malformed,
                    "samples": self.produced, "lag_s": self.lag_s, "max_lag_s": self.max_lag_s}
